add_executable(pitwall
  main.cpp
  command_line.cpp
  input_error.cpp
  track_command.cpp
  vehicle_command.cpp
  lto_command.cpp
  sim_command.cpp
  server_client.cpp
  event_stream_parser.cpp
  job_progress.cpp
  remote_commands.cpp
)
target_include_directories(pitwall PRIVATE ${CMAKE_SOURCE_DIR})
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(pitwall PRIVATE pitwall_solver PkgConfig::HTTPLIB)
