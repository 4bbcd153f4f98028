# tests of solver/track
target_sources(pitwall_unit_tests PRIVATE
  track_dataset_test.cpp
  track_format_test.cpp
  periodic_quintic_spline_test.cpp
  segment_grid_test.cpp
  track_geometry_test.cpp
  track_validation_test.cpp
)
