# The outside plant: a car written outside the project (no solver/ code), the judge of mpc-curv.
add_executable(outside_plant
  outside_plant_main.cpp
  car_parameters.cpp
  track_edges.cpp
  race_line_start.cpp
  actuators.cpp
  double_track_car.cpp
  child_process.cpp
  reply_stats.cpp
)
target_include_directories(outside_plant PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(outside_plant PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
