# The car binary (clients/car): unit tests of its parts, and the real binary on recorded streams.
add_executable(car_unit_tests
  state_message_test.cpp
  state_csv_test.cpp
  stale_guard_test.cpp
  command_message_test.cpp
  deadline_stats_test.cpp
  line_reader_test.cpp
  car_loop_test.cpp
  car_options_test.cpp
  line_command_test.cpp
  realtime_test.cpp
  line_loader_test.cpp
)
target_link_libraries(car_unit_tests PRIVATE pitwall_car GTest::gtest_main)
pitwall_precompile_headers(car_unit_tests EIGEN JSON GTEST)
pitwall_unit_tests(car_unit_tests TIMEOUT 60)

add_executable(car_stream_test car_stream_test.cpp)
target_link_libraries(car_stream_test PRIVATE pitwall_solver)
add_dependencies(car_stream_test mpc-curv pitwall)

set(CAR_FSG ${PITWALL_DATA_DIR}/tracks/amz_fssim/FSG.yaml)
set(CAR_RACELINE ${CMAKE_CURRENT_BINARY_DIR}/fsg_race_tum.csv)

# Fixture: the race line the car loads, exported by the real CLI.
add_test(NAME car.lto_raceline
         COMMAND pitwall lto --track ${CAR_FSG} --nodes 300 --format tum --out ${CAR_RACELINE})
set_tests_properties(car.lto_raceline PROPERTIES FIXTURES_SETUP car_raceline TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "\"status\":\"solved\"")

foreach(scenario clean faults replay replay_faults csv simlog rest rest_right_edge)
  add_test(NAME car.stream_${scenario}
           COMMAND car_stream_test --binary $<TARGET_FILE:mpc-curv> --track ${CAR_FSG}
                   --raceline ${CAR_RACELINE} --workdir ${CMAKE_CURRENT_BINARY_DIR}
                   --scenario ${scenario})
  set_tests_properties(car.stream_${scenario} PROPERTIES FIXTURES_REQUIRED car_raceline TIMEOUT 120)
endforeach()

# --realtime and --cpu through the binary: SCHED_FIFO as the ready line says, or a refusal that
# names the call and the capability (tests/car/realtime_binary_test.sh).
add_test(NAME car.realtime_scheduler
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/realtime_binary_test.sh $<TARGET_FILE:mpc-curv>
                 ${CAR_FSG} ${CAR_RACELINE} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(car.realtime_scheduler PROPERTIES FIXTURES_REQUIRED car_raceline TIMEOUT 60)

# Exit codes of the binary.
add_test(NAME car.usage_exit_2
         COMMAND sh -c "$<TARGET_FILE:mpc-curv> --track ${CAR_FSG} < /dev/null; test $? -eq 2")
add_test(NAME car.missing_raceline_exit_3
         COMMAND sh -c "$<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline /nonexistent.csv < /dev/null; test $? -eq 3")
add_test(NAME car.missing_replay_exit_3
         COMMAND sh -c "$<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} --replay /nonexistent.ndjson; test $? -eq 3")
set_tests_properties(car.missing_replay_exit_3 PROPERTIES FIXTURES_REQUIRED car_raceline)
add_test(NAME car.empty_stream_prints_stats
         COMMAND sh -c "$<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} < /dev/null 2>&1 >/dev/null | tail -n 1 | grep -q '\"event\":\"deadline_stats\",\"steps\":0'")
set_tests_properties(car.empty_stream_prints_stats PROPERTIES FIXTURES_REQUIRED car_raceline)
# A PITWALL_QP_KERNEL the binary does not know stops it at start-up, saying which value it was.
add_test(NAME car.unknown_qp_kernel_exit_2
         COMMAND sh -c "out=$(PITWALL_QP_KERNEL=fastest $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} < /dev/null 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q \"PITWALL_QP_KERNEL: unknown QP kernel 'fastest'\"")
set_tests_properties(car.unknown_qp_kernel_exit_2 PROPERTIES FIXTURES_REQUIRED car_raceline)
# The ready line says which copy of the QP solver runs (solver/mpc/mpc_qp.hpp).
add_test(NAME car.ready_names_the_qp_kernel
         COMMAND sh -c "PITWALL_QP_KERNEL=generic $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} < /dev/null 2>&1 >/dev/null | head -n 1 | grep -q '\"qp_kernel\":\"generic\"'")
set_tests_properties(car.ready_names_the_qp_kernel PROPERTIES FIXTURES_REQUIRED car_raceline)
# One corridor for both levels: the binary warns when the race line was planned in another one
# (a different car or edge margin), or records none, and says nothing for its own.
add_test(NAME car.corridor_warning_for_another_margin
         COMMAND sh -c "echo '{\"edge_margin_m\": 0.25}' > ${CMAKE_CURRENT_BINARY_DIR}/margin25.json && $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} --vehicle ${CMAKE_CURRENT_BINARY_DIR}/margin25.json < /dev/null 2>&1 >/dev/null | grep -q 'warning: the race line was planned in a corridor of car width 1.5 m, length 2.9 m, edge margin 0.1 m, this controller keeps car width 1.5 m, length 2.9 m, edge margin 0.25 m'")
add_test(NAME car.corridor_warning_for_a_line_without_one
         COMMAND sh -c "grep -v '^# corridor:' ${CAR_RACELINE} > ${CMAKE_CURRENT_BINARY_DIR}/no_corridor.csv && $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/no_corridor.csv < /dev/null 2>&1 >/dev/null | grep -q 'warning: the race line records no corridor'")
add_test(NAME car.no_corridor_warning_for_its_own_line
         COMMAND sh -c "out=$($<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} < /dev/null 2>&1 >/dev/null); echo \"$out\" | grep -q '\"event\":\"ready\"' && ! echo \"$out\" | grep -q warning")
set_tests_properties(car.corridor_warning_for_another_margin car.corridor_warning_for_a_line_without_one
                     car.no_corridor_warning_for_its_own_line
                     PROPERTIES FIXTURES_REQUIRED car_raceline TIMEOUT 60)

# The load_line message (docs/car.md, "Loading a new race line") answers in order with its seq:
# a request without a path is refused naming the field, a good line is loaded.
add_test(NAME car.load_line_without_path_is_refused
         COMMAND sh -c "printf '{\"type\":\"load_line\"}\\n' | $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} 2>/dev/null | grep -q '^{\"type\":\"line_rejected\",\"seq\":1,\"ok\":false,\"path\":\"\",\"error\":\"field .path. is missing'")
add_test(NAME car.load_line_loads_a_line
         COMMAND sh -c "printf '{\"type\":\"load_line\",\"path\":\"${CAR_RACELINE}\"}\\n' | $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} 2>/dev/null | grep -q '^{\"type\":\"line_loaded\",\"seq\":1,\"ok\":true'")
# A FIFO would block the control loop in its read: refused by what it is, not read.
add_test(NAME car.load_line_refuses_a_fifo
         COMMAND sh -c "d=$(mktemp -d) && mkfifo $d/line && printf '{\"type\":\"load_line\",\"path\":\"'$d/line'\"}\\n' | timeout 20 $<TARGET_FILE:mpc-curv> --track ${CAR_FSG} --raceline ${CAR_RACELINE} 2>/dev/null | grep -q 'line_rejected.*not a regular file'; rc=$?; rm -rf $d; exit $rc")
set_tests_properties(car.load_line_without_path_is_refused car.load_line_loads_a_line
                     car.load_line_refuses_a_fifo
                     PROPERTIES FIXTURES_REQUIRED car_raceline TIMEOUT 60)

# SIGHUP reads the race line again (docs/car.md, "Reloading the race line on SIGHUP") while the
# binary waits for a state: the start's file, then the one load_line named, a broken file and a
# FIFO refused with the old line kept; SIGTERM still ends the wait.
add_test(NAME car.sighup_reloads_the_line_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sighup_reload_test.sh $<TARGET_FILE:mpc-curv> ${CAR_FSG}
                 ${CAR_RACELINE})
set_tests_properties(car.sighup_reloads_the_line_file PROPERTIES FIXTURES_REQUIRED car_raceline
                     TIMEOUT 120)

add_subdirectory(outside_plant)

pitwall_default_test_timeout(120)
