# Storage and API handlers, tested without sockets.
add_executable(pitwall_service_tests
  storage_database_test.cpp
  job_store_test.cpp
  api_handlers_test.cpp
  api_jobs_test.cpp
  api_compare_test.cpp
  request_guard_test.cpp
)
target_link_libraries(pitwall_service_tests PRIVATE pitwall_api GTest::gtest_main)
target_compile_definitions(pitwall_service_tests PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")
gtest_discover_tests(pitwall_service_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
