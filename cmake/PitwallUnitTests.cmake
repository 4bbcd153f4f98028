# pitwall_unit_tests(TARGET TIMEOUT SECONDS): the ctests of a GoogleTest binary, labelled `unit`.
#
# Release builds register one ctest per test (gtest_discover_tests), so a failure or a timing
# names its test. Sanitizer builds (PITWALL_SANITIZE) register one ctest per test suite instead:
# there each process start costs about 0.3 CPU-s, and a suite's tests share what they cache in a
# static (the FSG race line of tests/unit/raceline/fsg_race_line.hpp is one solve per process),
# which per-test processes solve again and again. The sanitizer build also leaves out the tests
# of tests/sanitizer_skip.txt, by a negative gtest filter; a suite's ctest runs every other test
# of it and gtest's output names the one that fails. A suite's TIMEOUT is 900 s, the most
# ctest.every_test_has_a_timeout allows (TIMEOUT is the per-test limit of the Release build).
set(PITWALL_SANITIZER_SKIP_LIST ${CMAKE_SOURCE_DIR}/tests/sanitizer_skip.txt)

function(pitwall_unit_tests target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TIMEOUT" "")
  if(NOT PITWALL_SANITIZE)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS unit TIMEOUT ${arg_TIMEOUT})
    return()
  endif()
  # Read when ctest starts, like gtest_discover_tests' PRE_TEST mode: the binary lists its suites.
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake)
  file(GENERATE OUTPUT ${script} CONTENT "
set(binary \"$<TARGET_FILE:${target}>\")
set(skip_list \"${PITWALL_SANITIZER_SKIP_LIST}\")
include(\"${CMAKE_CURRENT_FUNCTION_LIST_DIR}/PitwallSuiteTestsAtCtest.cmake\")
pitwall_add_suite_tests(${target} 900)
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()
