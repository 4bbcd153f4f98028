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
  ${CMAKE_SOURCE_DIR}/solver/track/periodic_quintic_spline.cpp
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
# The request parsers of api/ that need no database: job options (and the worker's reading of
# them, which sizes the LTO grid from a track), Last-Event-ID, list cursors.
add_library(pitwall_fuzz_request_parsers STATIC
  ${CMAKE_SOURCE_DIR}/api/api_types.cpp
  ${CMAKE_SOURCE_DIR}/api/decimal_id.cpp
  ${CMAKE_SOURCE_DIR}/api/job_option_table.cpp
  ${CMAKE_SOURCE_DIR}/api/job_options.cpp
  ${CMAKE_SOURCE_DIR}/api/json_body.cpp
  ${CMAKE_SOURCE_DIR}/api/last_event_id.cpp
  ${CMAKE_SOURCE_DIR}/api/pagination.cpp
  ${CMAKE_SOURCE_DIR}/api/problem.cpp
  ${CMAKE_SOURCE_DIR}/api/worker_bounds.cpp
  ${CMAKE_SOURCE_DIR}/solver/lto/lto_grid.cpp
  ${CMAKE_SOURCE_DIR}/solver/lto/lto_memory.cpp
  ${CMAKE_SOURCE_DIR}/solver/lto/lto_scheme.cpp
  ${CMAKE_SOURCE_DIR}/solver/sim/actuator_input.cpp
  ${CMAKE_SOURCE_DIR}/solver/sim/plant_kind.cpp
  ${CMAKE_SOURCE_DIR}/solver/vehicle/model_kind.cpp
)
target_link_libraries(pitwall_fuzz_request_parsers PUBLIC pitwall_fuzz_parsers)
target_compile_options(pitwall_fuzz_request_parsers PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                                            -fno-omit-frame-pointer -g -O1)
foreach(harness fuzz_track fuzz_vehicle fuzz_json_depth fuzz_job_options fuzz_last_event_id
                fuzz_page_cursor)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE pitwall_fuzz_request_parsers)
  target_compile_options(${harness} PRIVATE ${_fuzz_flags})
  target_link_options(${harness} PRIVATE ${_fuzz_flags})
endforeach()
# The short run CI does (long runs: tests/fuzz/run.sh with more executions). fuzz_track builds
# and smooths every input: about 40 whole files/s under the sanitizers, so fewer runs of those,
# and more of inputs cut to 1 KB (some 3 000/s). The request parsers are fast: 20 000 runs are
# a few seconds each.
foreach(run fuzz_track:2000:200000 fuzz_track_1k:20000:1024 fuzz_vehicle:20000:200000
            fuzz_json_depth:20000:200000 fuzz_job_options:20000:200000
            fuzz_last_event_id:20000:200000 fuzz_page_cursor:20000:200000)
  string(REPLACE ":" ";" run ${run})
  list(GET run 0 name)
  list(GET run 1 count)
  list(GET run 2 max_len)
  string(REGEX REPLACE "_1k$" "" harness ${name})
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_COMMAND} -E env PITWALL_FUZZ_MAX_LEN=${max_len}
                   ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:${harness}> ${count})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endforeach()
