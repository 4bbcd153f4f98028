# The CLI contract, end to end on the built binary.
set(FSG ${PITWALL_DATA_DIR}/tracks/amz_fssim/FSG.yaml)
add_test(NAME cli.track_info COMMAND pitwall track info ${FSG})
set_tests_properties(cli.track_info PROPERTIES PASS_REGULAR_EXPRESSION "\"length_m\":")
add_test(NAME cli.vehicle_default COMMAND pitwall vehicle default)
set_tests_properties(cli.vehicle_default PROPERTIES PASS_REGULAR_EXPRESSION "\"mass_kg\": 190")
add_test(NAME cli.lto_fsg COMMAND pitwall lto --track ${FSG} --nodes 300 --out ${CMAKE_CURRENT_BINARY_DIR}/fsg.csv)
set_tests_properties(cli.lto_fsg PROPERTIES PASS_REGULAR_EXPRESSION "\"status\":\"solved\"")
add_test(NAME cli.lto_bad_track COMMAND pitwall lto --track ${PITWALL_DATA_DIR}/tracks/amz_fssim/skidpad.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/bad.csv)
set_tests_properties(cli.lto_bad_track PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.lto_bad_track_message COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${PITWALL_DATA_DIR}/tracks/amz_fssim/skidpad.yaml --out /tmp/never.csv; test $? -eq 3")
add_test(NAME cli.lto_not_solved_exit_1 COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 100 --max-iter 2 --out ${CMAKE_CURRENT_BINARY_DIR}/limit.csv; test $? -eq 1 && test ! -e ${CMAKE_CURRENT_BINARY_DIR}/limit.csv")
# A budget below what the track's losses alone take: refused before the solve, exit 2, naming it.
add_test(NAME cli.lto_energy_budget_too_small COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --energy-per-lap-kwh 0.01 --out ${CMAKE_CURRENT_BINARY_DIR}/budget.csv 2> ${CMAKE_CURRENT_BINARY_DIR}/budget.err; test $? -eq 2 && grep -q 'energy_per_lap_kwh: the budget of 0.01 kWh' ${CMAKE_CURRENT_BINARY_DIR}/budget.err && test ! -e ${CMAKE_CURRENT_BINARY_DIR}/budget.csv")
add_test(NAME cli.usage_exit_2 COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes x --out /tmp/x.csv; test $? -eq 2")
add_test(NAME cli.unwritable_output_exit_4 COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 100 --out /nonexistent-dir/x.csv; test $? -eq 4")
add_test(NAME cli.bad_vehicle_exit_3 COMMAND sh -c "echo '{\"mass_kg\": -1}' > ${CMAKE_CURRENT_BINARY_DIR}/bad_vehicle.json && $<TARGET_FILE:pitwall> lto --track ${FSG} --vehicle ${CMAKE_CURRENT_BINARY_DIR}/bad_vehicle.json --out /tmp/x.csv | grep -q '\"key\":\"mass_kg\"'")
# Every solved result carries its sensitivities; --sensitivities prints them as a table on
# stderr, mass first among the car's inertia (jq: the JSON's largest effect comes first). The
# default model is the car's: the CoG height enters it, the actuators' lags do not.
add_test(NAME cli.lto_sensitivities COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 150 --sensitivities --out ${CMAKE_CURRENT_BINARY_DIR}/sens.csv 2> ${CMAKE_CURRENT_BINARY_DIR}/sens.err | tail -n 1 | jq -e '.model == \"car\" and .sensitivities.quantity == \"lap_time_s\" and (.sensitivities.parameters | map(.key) | index(\"mass_kg\")) != null and (.sensitivities.parameters[0].s_per_percent | fabs) >= (.sensitivities.parameters[1].s_per_percent | fabs) and (.sensitivities.parameters | map(.key) | index(\"plant.cog_height_m\")) != null and (.sensitivities.not_in_model | index(\"plant.steering_time_constant_s\")) != null and (.sensitivities.not_in_model | index(\"plant.cog_height_m\")) == null' && grep -q '^  mass_kg ' ${CMAKE_CURRENT_BINARY_DIR}/sens.err")
add_test(NAME cli.lto_json_export COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 150 --format json --out ${CMAKE_CURRENT_BINARY_DIR}/fsg.json && grep -q '\"points\"' ${CMAKE_CURRENT_BINARY_DIR}/fsg.json")
# --model: the LTO's line records the model in its JSON line and its TUM header; pitwall sim
# names the controller's model and the line's, and warns when they differ; a bad name is exit 2.
add_test(NAME cli.lto_model_car_is_recorded COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 300 --model car --out ${CMAKE_CURRENT_BINARY_DIR}/car_line.csv | grep -q '\"model\":\"car\"' && grep -qx '# model: car' ${CMAKE_CURRENT_BINARY_DIR}/car_line.csv && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/car_line.csv --model paper --max-time 2 2> ${CMAKE_CURRENT_BINARY_DIR}/car_sim.err | grep '\"raceline_model\":\"car\"' | grep -q '\"model\":\"paper\"' && grep -q 'planned with the car model, the controller predicts with the paper model' ${CMAKE_CURRENT_BINARY_DIR}/car_sim.err")
# The default levels agree: a default line is the car model's, and a default sim drives it with
# the car model without a warning.
add_test(NAME cli.default_model_is_the_car_at_both_levels COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 300 --out ${CMAKE_CURRENT_BINARY_DIR}/default_line.csv | grep -q '\"model\":\"car\"' && grep -qx '# model: car' ${CMAKE_CURRENT_BINARY_DIR}/default_line.csv && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/default_line.csv --max-time 2 2> ${CMAKE_CURRENT_BINARY_DIR}/default_sim.err | grep '\"raceline_model\":\"car\"' | grep -q '\"model\":\"car\"' && ! grep -q 'planned with' ${CMAKE_CURRENT_BINARY_DIR}/default_sim.err")
add_test(NAME cli.model_usage_exit_2 COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --model bicycle --out /tmp/x.csv; test $? -eq 2 && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline /tmp/x.csv --model full; test $? -eq 2")
# pitwall sim: the closed loop runs to a defined end (completed -> 0, anything else -> 1) and says
# which; a race line it cannot read is exit 3.
add_test(NAME cli.sim_reports_a_status COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 300 --out ${CMAKE_CURRENT_BINARY_DIR}/sim_line.csv >/dev/null && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/sim_line.csv --max-time 3 --out ${CMAKE_CURRENT_BINARY_DIR}/sim_log.csv > ${CMAKE_CURRENT_BINARY_DIR}/sim.json; rc=$?; test $rc -le 1 && grep -q '\"status\":\"' ${CMAKE_CURRENT_BINARY_DIR}/sim.json && grep -q '\"solve_ms\"' ${CMAKE_CURRENT_BINARY_DIR}/sim.json && head -1 ${CMAKE_CURRENT_BINARY_DIR}/sim_log.csv | grep -q time")
# --plant: full by default, model on request, anything else a usage error; --plant-vehicle is read
# and validated like --vehicle (a bad key is exit 3 naming it).
add_test(NAME cli.sim_plant_default_full_and_model COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 300 --out ${CMAKE_CURRENT_BINARY_DIR}/plant_line.csv >/dev/null && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/plant_line.csv --max-time 2 | grep -q '\"plant\":\"full\"' && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/plant_line.csv --max-time 2 --plant model | grep -q '\"plant\":\"model\"'")
add_test(NAME cli.sim_bad_plant_exit_2 COMMAND sh -c "$<TARGET_FILE:pitwall> sim --track ${FSG} --raceline /tmp/x.csv --plant car; test $? -eq 2")
add_test(NAME cli.sim_bad_plant_vehicle_exit_3 COMMAND sh -c "echo '{\"plant\": {\"cog_height_m\": -1}}' > ${CMAKE_CURRENT_BINARY_DIR}/bad_plant.json && $<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 150 --out ${CMAKE_CURRENT_BINARY_DIR}/bad_plant_line.csv >/dev/null; $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/bad_plant_line.csv --plant-vehicle ${CMAKE_CURRENT_BINARY_DIR}/bad_plant.json | grep -q 'plant.cog_height_m'")
add_test(NAME cli.sim_bad_raceline_exit_3 COMMAND sh -c "echo 'not a race line' > ${CMAKE_CURRENT_BINARY_DIR}/bad_line.csv && $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/bad_line.csv; test $? -eq 3")
# Issues 26 and 27: every FS-size closed track laps on the full plant with either wiring of the
# car on the default levels (the car model), no corner over 0.1 m past an edge, within 6% of the
# LTO, targets within 1.5% of rates (21 LTO solves, 42 laps).
add_test(NAME cli.closed_loop_fs_tracks_both_wirings
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_fs_tracks_test.sh ${CMAKE_SOURCE_DIR}
         ${CMAKE_BINARY_DIR} ${PITWALL_DATA_DIR})
set_tests_properties(cli.closed_loop_fs_tracks_both_wirings PROPERTIES TIMEOUT 900 LABELS cli)
# The commands that talk to a server, against a real pitwall-server on a free port.
add_test(NAME cli.remote_commands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/remote_commands_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> ${FSG})
set_tests_properties(cli.remote_commands PROPERTIES TIMEOUT 300)
# pitwall sweep against a real server: a 2 x 2 sweep's table and CSV, its exit codes. ~5 s.
add_test(NAME cli.sweep_command COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_command_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> ${FSG})
set_tests_properties(cli.sweep_command PROPERTIES TIMEOUT 120)
# pitwall frontier against a real server: a 3-budget FSG frontier's table and CSV, the exit codes
# of bad ranges. ~10 s idle.
add_test(NAME cli.frontier_command COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/frontier_command_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> ${FSG})
set_tests_properties(cli.frontier_command PROPERTIES TIMEOUT 240 LABELS cli)
# pitwall log and pitwall analysis against a real server: an FSG solve and a one-lap sim.
add_test(NAME cli.lap_commands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lap_commands_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> ${FSG})
set_tests_properties(cli.lap_commands PROPERTIES TIMEOUT 300)
# The README's curl section as written, against a fresh server: each answer checked (ids, HTTP
# codes, the fields its jq filters pick); a command the test has no check for fails it too.
# Two FSG solves, an Euler solve and a two-lap sim: about 15 s in Release on the loaded VM.
add_test(NAME cli.readme_curl_section COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_curl_test.sh
         ${CMAKE_SOURCE_DIR}/README.md $<TARGET_FILE_DIR:pitwall> ${PITWALL_DATA_DIR})
set_tests_properties(cli.readme_curl_section PROPERTIES TIMEOUT 300 LABELS "cli;readme")
# pitwall regress: the shipped CI suite passes against its baseline; a worsened car fails (exit 1)
# naming the case and by how much; against a server, history and "since which run".
set(REGRESS_DIR ${CMAKE_SOURCE_DIR}/tests/regress)
add_test(NAME cli.regress_passes COMMAND pitwall regress --suite ${REGRESS_DIR}/ci_smoke.json --local
         --data-dir ${PITWALL_DATA_DIR}/tracks --baseline ${REGRESS_DIR}/ci_smoke_baseline.json
         --junit ${CMAKE_CURRENT_BINARY_DIR}/regress-junit.xml --html ${CMAKE_CURRENT_BINARY_DIR}/regress.html)
add_test(NAME cli.regress_worsened_car_fails COMMAND sh -c "$<TARGET_FILE:pitwall> regress --suite ${REGRESS_DIR}/ci_smoke_worsened.json --local --data-dir ${PITWALL_DATA_DIR}/tracks --baseline ${REGRESS_DIR}/ci_smoke_baseline.json --junit ${CMAKE_CURRENT_BINARY_DIR}/worse-junit.xml --html ${CMAKE_CURRENT_BINARY_DIR}/worse.html > ${CMAKE_CURRENT_BINARY_DIR}/worse.json; test $? -eq 1 && grep -q 'FSG/gotthard' ${CMAKE_CURRENT_BINARY_DIR}/worse.json && grep -q 'lap time' ${CMAKE_CURRENT_BINARY_DIR}/worse-junit.xml")
add_test(NAME cli.regress_bad_suite_exit_3 COMMAND sh -c "echo '{\"name\":\"x\",\"cases\":[{\"track\":\"nope.csv\"}]}' > ${CMAKE_CURRENT_BINARY_DIR}/bad_suite.json && $<TARGET_FILE:pitwall> regress --suite ${CMAKE_CURRENT_BINARY_DIR}/bad_suite.json --local --baseline ${REGRESS_DIR}/ci_smoke_baseline.json > ${CMAKE_CURRENT_BINARY_DIR}/bad_suite.out; test $? -eq 3 && grep -q 'no file' ${CMAKE_CURRENT_BINARY_DIR}/bad_suite.out")
# Each case's result names the model it was planned with (the suite's options say none: car, the
# default): the log line of the suite's three car cases (two on the default, one that asks for
# it; the fourth asks for paper), and the record posted to a server's history.
add_test(NAME cli.regress_records_the_model COMMAND sh -c "$<TARGET_FILE:pitwall> regress --suite ${REGRESS_DIR}/ci_smoke.json --local --data-dir ${PITWALL_DATA_DIR}/tracks --baseline ${REGRESS_DIR}/ci_smoke_baseline.json --junit ${CMAKE_CURRENT_BINARY_DIR}/model-junit.xml --html ${CMAKE_CURRENT_BINARY_DIR}/model.html 2>&1 >/dev/null | grep -c ': solved (model car), lap' | grep -qx 3")
add_test(NAME cli.regress_against_server COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/regress_server_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> ${REGRESS_DIR})
# Four suite runs with LTO solves and closed-loop laps: 25 s in Release, 122 s under ASan on a
# quiet machine, over 300 s under ASan beside other work (2026-12-20).
set_tests_properties(cli.regress_against_server PROPERTIES TIMEOUT 900)
# --help / -h on every subcommand (stdout, exit 0), --version, and the two other binaries' --help.
add_test(NAME cli.help_and_version COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/help_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> $<TARGET_FILE:mpc-curv>)
# A PITWALL_QP_KERNEL that names no kernel of this build stops the server before it serves
# (exit 2, the message names the value) instead of failing every sim job.
add_test(NAME cli.server_refuses_an_unknown_qp_kernel
         COMMAND sh -c "out=$(PITWALL_QP_KERNEL=fastest $<TARGET_FILE:pitwall-server> --port 0 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q \"PITWALL_QP_KERNEL: unknown QP kernel 'fastest'\"")
set_tests_properties(cli.server_refuses_an_unknown_qp_kernel PROPERTIES TIMEOUT 30)
# The sim JSON names the copy of the QP solver that ran; PITWALL_QP_KERNEL=generic selects it.
add_test(NAME cli.sim_names_its_qp_kernel COMMAND sh -c "$<TARGET_FILE:pitwall> lto --track ${FSG} --nodes 150 --out ${CMAKE_CURRENT_BINARY_DIR}/kernel_line.csv >/dev/null && PITWALL_QP_KERNEL=generic $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline ${CMAKE_CURRENT_BINARY_DIR}/kernel_line.csv --max-time 1 | grep -q '\"qp_kernel\":\"generic\"'")
add_test(NAME cli.sim_unknown_qp_kernel_exit_2 COMMAND sh -c "out=$(PITWALL_QP_KERNEL=avx3 $<TARGET_FILE:pitwall> sim --track ${FSG} --raceline /tmp/x.csv 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q \"PITWALL_QP_KERNEL: unknown QP kernel 'avx3'\"")
# A refined grid whose start from the coarser solution fails is solved again from the usual
# guess: from the robustness sweep, the 21_05_2023 centre line with D = 1.8 and m = 190 kg went
# to a point of local infeasibility from the interpolated start, and the coarse line (2 cm past
# an edge between its points) was reported as failed. About 20 s; not in the sanitizer build.
if(NOT PITWALL_SANITIZE)
  set(_sweep_track ${PITWALL_DATA_DIR}/tracks/epfl_track_database/21_05_2023/21_05_2023_center_line.csv)
  add_test(NAME cli.lto_refined_grid_retries_from_the_guess
           COMMAND sh -c "$<TARGET_FILE:pitwall> vehicle default | jq '.tire_front.D = 1.8 | .tire_rear.D = 1.8 | .mass_kg = 190' > ${CMAKE_CURRENT_BINARY_DIR}/grippy.json && $<TARGET_FILE:pitwall> lto --track ${_sweep_track} --vehicle ${CMAKE_CURRENT_BINARY_DIR}/grippy.json --nodes 59 --out ${CMAKE_CURRENT_BINARY_DIR}/grippy.csv | tail -n 1 | jq -e '.status == \"solved\" and .refinements > 0 and .max_track_violation_m < 0.01'")
  set_tests_properties(cli.lto_refined_grid_retries_from_the_guess PROPERTIES TIMEOUT 300)
endif()

# pitwall identify on a lap of the full plant with less grip than the vehicle file's.
add_test(NAME cli.identify COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identify_test.sh
         $<TARGET_FILE:pitwall> ${FSG})
set_tests_properties(cli.identify PROPERTIES TIMEOUT 300)
# pitwall identify-job against a real server: the log uploaded, the identify job followed, the
# identified car and its race line fetched and checked against the API and the plant's grip; a
# broken log is the server's 400.
add_test(NAME cli.identify_job_command COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identify_job_test.sh
         $<TARGET_FILE:pitwall> $<TARGET_FILE:pitwall-server> ${FSG})
set_tests_properties(cli.identify_job_command PROPERTIES TIMEOUT 300 LABELS cli)

pitwall_default_test_timeout(300)
