# Every ctest has a TIMEOUT, so a test that hangs fails within minutes under its own name instead
# of eating CI's whole time budget. Call pitwall_default_test_timeout(SECONDS) at the end of a
# folder's CMakeLists.txt: each test added there without a TIMEOUT of its own gets SECONDS.
# Tests found by gtest_discover_tests get theirs from its PROPERTIES; the ctest
# `ctest.every_test_has_a_timeout` checks the whole list as ctest sees it.
function(pitwall_default_test_timeout seconds)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property(${test} TIMEOUT timeout)
    if(NOT timeout)
      set_tests_properties(${test} PROPERTIES TIMEOUT ${seconds})
    endif()
  endforeach()
endfunction()
