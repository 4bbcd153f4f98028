# Race line input (TUM / JSON exports of `pitwall lto`) and the MPC-Curv reference path.
target_sources(pitwall_solver PRIVATE
  periodic_lap.cpp
  periodic_profile.cpp
  race_line.cpp
  race_line_comparison.cpp
  race_line_error.cpp
  race_line_file.cpp
  race_line_json.cpp
  race_line_tum.cpp
  reference_path.cpp
)
