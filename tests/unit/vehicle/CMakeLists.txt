# tests of solver/vehicle
target_sources(pitwall_unit_tests PRIVATE
  corridor_test.cpp
  vehicle_default_test.cpp
  vehicle_json_test.cpp
  vehicle_plant_section_test.cpp
  vehicle_validation_test.cpp)
