# A sanitizer build links libasan/libubsan, which the runtime image rightly does not have.
if(NOT PITWALL_SANITIZE)
  add_test(NAME docker.dockerfile_matches_ci
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dockerfile_matches_ci.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
endif()
