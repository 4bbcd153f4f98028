target_sources(pitwall_unit_tests PRIVATE
  collocation_interpolant_test.cpp
  lto_derivatives_test.cpp
  lto_circle_test.cpp
  lto_corridor_test.cpp
  lto_track_test.cpp
  lto_consistency_test.cpp
  lto_linear_solver_test.cpp
  multiplier_resampling_test.cpp
  lap_time_sensitivity_test.cpp
  sweep_plan_test.cpp
  lto_power_test.cpp
)
