# pitwall-server: config, HTTP listener, job supervisor, worker processes.
add_library(pitwall_server_core STATIC
  bounded_head_server.cpp
  bounded_head_stream.cpp
  budgeted_track_parser.cpp
  child_environment.cpp
  child_process.cpp
  file_descriptor.cpp
  request_auth.cpp
  http_server.cpp
  job_supervisor.cpp
  job_worker.cpp
  sweep_worker.cpp
  identify_worker.cpp
  lto_job_steps.cpp
  process_memory.cpp
  server_config.cpp
  track_parse_protocol.cpp
  track_parser_process.cpp
)
target_include_directories(pitwall_server_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_server_core PUBLIC pitwall_api PkgConfig::HTTPLIB)
pitwall_precompile_headers(pitwall_server_core EIGEN JSON HTTPLIB)
add_executable(pitwall-server main.cpp)
target_compile_definitions(pitwall-server PRIVATE
  PITWALL_DEFAULT_WEB_ROOT="${CMAKE_SOURCE_DIR}/clients/web")
target_link_libraries(pitwall-server PRIVATE pitwall_server_core)
if(PITWALL_SANITIZE)
  # GCC 12 at -O1 with the sanitizers reports a false -Wmaybe-uninitialized inside libstdc++'s
  # std::regex compiler (GCC bug 105562); the route patterns are compiled here.
  set_source_files_properties(http_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
