# What the car's log says about the car: its accelerations, and the vehicle parameters that
# explain them best (the lap-2 pipeline, docs/identify.md).
target_sources(pitwall_solver PRIVATE
  adaptive_closed_loop.cpp
  identification_json.cpp
  motion_samples.cpp
  vehicle_identification.cpp
)
