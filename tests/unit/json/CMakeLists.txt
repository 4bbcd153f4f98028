# tests of solver/json
target_sources(pitwall_unit_tests PRIVATE json_depth_test.cpp)
