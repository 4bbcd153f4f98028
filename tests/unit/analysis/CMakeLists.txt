# tests of solver/analysis
target_sources(pitwall_unit_tests PRIVATE
  driven_laps_test.cpp
  friction_envelope_test.cpp
  lap_sectors_test.cpp
)
