find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(pitwall_unit_tests)
target_link_libraries(pitwall_unit_tests PRIVATE pitwall_solver GTest::gtest_main)
target_compile_definitions(pitwall_unit_tests PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")
add_subdirectory(unit)
gtest_discover_tests(pitwall_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(PITWALL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(cli)
add_subdirectory(car)
