# tests of solver/raceline
target_sources(pitwall_unit_tests PRIVATE
  race_line_comparison_test.cpp
  race_line_file_test.cpp
  reference_path_test.cpp
)
