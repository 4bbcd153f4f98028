target_sources(pitwall_unit_tests PRIVATE
  lto_derivatives_test.cpp
  lto_circle_test.cpp
  lto_track_test.cpp
  lto_consistency_test.cpp
)
