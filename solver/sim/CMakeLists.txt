# Closed-loop simulator: plant, lap timing, noise, run loop, logs.
target_sources(pitwall_solver PRIVATE
  actuator_input.cpp
  actuators.cpp
  combined_slip.cpp
  full_plant_dynamics.cpp
  lap_timer.cpp
  measurement_delay.cpp
  measurement_noise_source.cpp
  plant.cpp
  plant_kind.cpp
  sim_plant.cpp
  sim_report.cpp
  solve_time_stats.cpp
  simulator.cpp
  wheel_loads.cpp
)
