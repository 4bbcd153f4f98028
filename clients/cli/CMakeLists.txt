add_executable(pitwall
  main.cpp
  command_line.cpp
  input_error.cpp
  track_command.cpp
  vehicle_command.cpp
  lto_command.cpp
  sim_command.cpp
)
target_include_directories(pitwall PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall PRIVATE pitwall_solver)
