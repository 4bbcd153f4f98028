# tests of solver/sim
target_sources(pitwall_unit_tests PRIVATE
  actuators_test.cpp
  full_plant_physics_test.cpp
  full_plant_run_test.cpp
  measurement_delay_test.cpp
  sim_plant_test.cpp
  sim_report_test.cpp
  sim_run_test.cpp
  plant_power_limit_test.cpp
)
