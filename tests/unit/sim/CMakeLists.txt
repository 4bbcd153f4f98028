# tests of solver/sim
target_sources(pitwall_unit_tests PRIVATE
  sim_plant_test.cpp
  sim_report_test.cpp
  sim_run_test.cpp
)
