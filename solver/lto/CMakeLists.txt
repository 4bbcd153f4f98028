target_sources(pitwall_solver PRIVATE
  collocation_interpolant.cpp
  lto_grid.cpp
  lto_memory.cpp
  lto_initial_guess.cpp
  lto_nlp.cpp
  lto_options.cpp
  lto_scheme.cpp
  multiplier_resampling.cpp
  path_consistency.cpp
  race_line_sampling.cpp
  stage_sparsity.cpp
  lto_solver.cpp
  lto_vehicle.cpp
  lap_time_sensitivity.cpp
  regularization_adjoint.cpp
  race_line_export.cpp
)
