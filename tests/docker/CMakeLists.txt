# A sanitizer build links libasan/libubsan, which the runtime image rightly does not have.
if(NOT PITWALL_SANITIZE)
  add_test(NAME docker.dockerfile_matches_ci
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dockerfile_matches_ci.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
endif()
# The -l flags pkg-config gives the build all come from install-deps.sh's packages (issue 13).
add_test(NAME docker.install_deps_cover_link_flags
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_deps_cover_link_flags.sh)

pitwall_default_test_timeout(300)
