# Integration tests: the real pitwall-server on a free loopback port with a temporary database.
add_library(pitwall_test_server STATIC server_process.cpp nginx_process.cpp)
target_include_directories(pitwall_test_server PUBLIC ${CMAKE_SOURCE_DIR})

add_executable(pitwall_integration_tests
  api_client.cpp
  bad_input_test.cpp
  client_quota_test.cpp
  fair_queue_test.cpp
  frontier_test.cpp
  hostile_json_test.cpp
  hostile_track_test.cpp
  identify_test.cpp
  job_limits_test.cpp
  idempotency_race_test.cpp
  jobs_test.cpp
  nginx_proxy_test.cpp
  node_faults_test.cpp
  postgres_server_test.cpp
  recovery_test.cpp
  request_memory_test.cpp
  request_guard_test.cpp
  request_head_test.cpp
  secrets_test.cpp
  small_findings_test.cpp
  stream_wakeup_test.cpp
  sweep_test.cpp
  system_test.cpp
  track_parse_budget_test.cpp
  tracks_test.cpp
)
target_link_libraries(pitwall_integration_tests PRIVATE
  pitwall_test_server pitwall_test_postgres pitwall_api PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(pitwall_integration_tests PRIVATE
  PITWALL_DATA_DIR="${PITWALL_DATA_DIR}"
  PITWALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PITWALL_SERVER_BINARY="$<TARGET_FILE:pitwall-server>")
add_dependencies(pitwall_integration_tests pitwall-server)
pitwall_precompile_headers(pitwall_integration_tests EIGEN JSON GTEST HTTPLIB)
# Each test starts its own server in its own temporary directory, so they can run in parallel.
gtest_discover_tests(pitwall_integration_tests
  TEST_PREFIX "integration."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration TIMEOUT 300)
