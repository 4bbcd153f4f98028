# libFuzzer harnesses for the parsers (issue 14). Only with clang and -DPITWALL_FUZZ=ON, in a
# build of their own (tests/fuzz/run.sh). The parsers are compiled here from their sources, so
# the fuzz build does not compile the rest of the solver.
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                -fno-omit-frame-pointer -g -O1)
add_library(pitwall_fuzz_parsers STATIC
  ${CMAKE_SOURCE_DIR}/solver/json/json_depth.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/centerline_csv.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/centerline_validation.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/closed_polyline.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/cone_centerline.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/cone_csv.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/cone_loop.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/cone_yaml.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/delimited_text.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/json_track.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/loop_crossing.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/periodic_smoother.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/periodic_spline.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/segment_grid.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/track.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/track_error.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/track_fit.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/track_limits.cpp
  ${CMAKE_SOURCE_DIR}/solver/track/track_source.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/default_vehicle.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/nearest_key.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/plant_fields.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/vehicle_error.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/vehicle_json.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/vehicle_schema.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/vehicle_validation.cpp
)
target_include_directories(pitwall_fuzz_parsers PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pitwall_fuzz_parsers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                           PRIVATE yaml-cpp)
target_compile_options(pitwall_fuzz_parsers PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                                    -fno-omit-frame-pointer -g -O1)
foreach(harness fuzz_track fuzz_vehicle fuzz_json_depth)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE pitwall_fuzz_parsers)
  target_compile_options(${harness} PRIVATE ${_fuzz_flags})
  target_link_options(${harness} PRIVATE ${_fuzz_flags})
endforeach()
# The short run CI does (long runs: tests/fuzz/run.sh with more executions). fuzz_track builds
# and smooths every input: about 40 inputs/s under the sanitizers, so fewer runs.
foreach(run fuzz_track:2000 fuzz_vehicle:20000 fuzz_json_depth:20000)
  string(REPLACE ":" ";" run ${run})
  list(GET run 0 harness)
  list(GET run 1 count)
  add_test(NAME fuzz.${harness}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:${harness}> ${count})
  set_tests_properties(fuzz.${harness} PROPERTIES LABELS fuzz TIMEOUT 900)
endforeach()
