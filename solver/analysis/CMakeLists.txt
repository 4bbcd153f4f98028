# What a race engineer reads from a lap: its sectors, the car's friction envelope, the laps of a
# driven log.
target_sources(pitwall_solver PRIVATE
  driven_laps.cpp
  driven_log.cpp
  friction_envelope.cpp
  lap_sectors.cpp
)
