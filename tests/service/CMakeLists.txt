# Storage and API handlers (and the regress report), tested without sockets. The storage contract runs on SQLite and on a
# throwaway PostgreSQL server that the tests start themselves (postgres_test_server.hpp).
# The throwaway PostgreSQL server of the storage contract and the integration tests.
add_library(pitwall_test_postgres STATIC postgres_test_server.cpp)
target_include_directories(pitwall_test_postgres PUBLIC ${CMAKE_SOURCE_DIR})

add_executable(pitwall_service_tests
  busy_retry_test.cpp
  client_quotas_test.cpp
  storage_database_test.cpp
  storage_contract_test.cpp
  postgres_database_test.cpp
  postgres_listener_test.cpp
  job_store_test.cpp
  api_handlers_test.cpp
  api_jobs_test.cpp
  api_logs_test.cpp
  api_compare_test.cpp
  api_analysis_test.cpp
  job_progress_estimate_test.cpp
  job_option_table_test.cpp
  sweep_options_test.cpp
  request_guard_test.cpp
  regress_report_test.cpp
  utf8_prefix_test.cpp
)
target_link_libraries(pitwall_service_tests PRIVATE pitwall_api pitwall_regress pitwall_test_postgres
  GTest::gtest_main)
target_compile_definitions(pitwall_service_tests PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}"
  PITWALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
pitwall_precompile_headers(pitwall_service_tests REUSE_FROM pitwall_unit_tests)
pitwall_unit_tests(pitwall_service_tests TIMEOUT 300)
