add_executable(pitwall
  main.cpp
  command_usage.cpp
  command_line.cpp
  input_error.cpp
  track_command.cpp
  vehicle_command.cpp
  identify_command.cpp
  lto_command.cpp
  sim_command.cpp
  remote_commands.cpp
  sweep_command.cpp
  sweep_job.cpp
  frontier_command.cpp
  identify_job_command.cpp
  remote_command_support.cpp
  lap_commands.cpp
  job_option_flags.cpp
  result_summary.cpp
  regress_command.cpp
)
target_include_directories(pitwall PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall PRIVATE pitwall_solver pitwall_job_options pitwall_server_client
  pitwall_regress)
pitwall_precompile_headers(pitwall REUSE_FROM pitwall_regress)

# The client side of the HTTP API, shared by the remote commands and `pitwall regress`.
add_library(pitwall_server_client STATIC
  server_client.cpp
  event_stream_parser.cpp
  job_progress.cpp
)
target_include_directories(pitwall_server_client PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_server_client PUBLIC PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
pitwall_precompile_headers(pitwall_server_client JSON HTTPLIB)
