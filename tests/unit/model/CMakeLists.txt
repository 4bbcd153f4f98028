target_sources(pitwall_unit_tests PRIVATE model_derivatives_test.cpp low_speed_branch_test.cpp car_model_test.cpp
  powertrain_test.cpp)
