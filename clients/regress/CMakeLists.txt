# The nightly lap-time regression: suites, local and server runs, comparison, reports.
add_library(pitwall_regress STATIC
  regress_suite.cpp
  regress_runner.cpp
  regress_compare.cpp
  regress_report.cpp
)
target_include_directories(pitwall_regress PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_regress PUBLIC pitwall_api pitwall_server_client)
pitwall_precompile_headers(pitwall_regress EIGEN JSON HTTPLIB)
