# Closed-loop simulator: plant, lap timing, noise, run loop, logs.
target_sources(pitwall_solver PRIVATE
  lap_timer.cpp
  measurement_noise_source.cpp
  plant.cpp
  sim_report.cpp
  solve_time_stats.cpp
  simulator.cpp
)
