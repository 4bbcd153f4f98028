find_package(GTest REQUIRED)
include(GoogleTest)
include(${CMAKE_SOURCE_DIR}/cmake/PitwallTesting.cmake)
include(${CMAKE_SOURCE_DIR}/cmake/PitwallUnitTests.cmake)

add_executable(pitwall_unit_tests)
target_link_libraries(pitwall_unit_tests PRIVATE pitwall_solver GTest::gtest_main)
target_compile_definitions(pitwall_unit_tests PRIVATE PITWALL_DATA_DIR="${PITWALL_DATA_DIR}")
pitwall_precompile_headers(pitwall_unit_tests EIGEN JSON GTEST)
add_subdirectory(unit)
# Label unit: what the sanitizer build runs (tests/run.sh), one ctest per suite there.
pitwall_unit_tests(pitwall_unit_tests TIMEOUT 600)

add_subdirectory(integration)
if(PITWALL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(cli)
add_subdirectory(car)
add_subdirectory(service)
add_subdirectory(docker)

# Every ctest has a TIMEOUT (cmake/PitwallTesting.cmake); this checks the list ctest really runs.
add_test(NAME ctest.every_test_has_a_timeout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/every_test_has_a_timeout.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ctest.every_test_has_a_timeout PROPERTIES TIMEOUT 60)

# The sanitizer build leaves out the tests of tests/sanitizer_skip.txt; a renamed test must not
# leave a stale name there. Checked where ctest lists tests by name (not suites).
if(NOT PITWALL_SANITIZE)
  add_test(NAME ctest.sanitizer_skip_list_names_real_tests
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer_skip_list.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(ctest.sanitizer_skip_list_names_real_tests PROPERTIES TIMEOUT 60)
endif()
