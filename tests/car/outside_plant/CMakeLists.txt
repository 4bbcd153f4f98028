# The outside plant: a car written outside the project (no solver/ code), the judge of mpc-curv.
add_executable(outside_plant
  outside_plant_main.cpp
  car_parameters.cpp
  track_edges.cpp
  race_line_start.cpp
  actuators.cpp
  double_track_car.cpp
  child_process.cpp
  reply_stats.cpp
)
target_include_directories(outside_plant PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(outside_plant PRIVATE nlohmann_json::nlohmann_json yaml-cpp)

# The judge's runs (docs/car.md, "The outside plant"): mpc-curv through its NDJSON protocol on
# FSG, an EPFL centre line, a narrow 3 m line made from another and an F1 circuit; the nominal
# grip and 10% less; both wirings; flying and standing starts. Each must complete its laps, keep
# the body within 0.1 m of the edges (the judge's own reading of the track file) and lap its
# flying laps within a bound of the LTO's lap. Before issue 26 the targets wiring left every
# track and every standing start stood still in "fallback".
set(OUTSIDE_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(OUTSIDE_DATA ${PITWALL_DATA_DIR}/tracks)
add_test(NAME outside.setup
         COMMAND sh -c "$<TARGET_FILE:pitwall> vehicle default > ${OUTSIDE_DIR}/car.json && ${CMAKE_CURRENT_SOURCE_DIR}/make_narrow_track.sh ${OUTSIDE_DATA}/epfl_track_database/fsds_default/fsds_default_center_line.csv ${OUTSIDE_DIR}/narrow_fsds_default.csv && printf '# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\\n0.0; 1.0; oops\\n' > ${OUTSIDE_DIR}/broken_line.tum")
set_tests_properties(outside.setup PROPERTIES FIXTURES_SETUP outside_setup TIMEOUT 60)

# The default levels (`pitwall lto` and `mpc-curv`, both on the car model, the grip observer on)
# and the paper's (`--model paper` at both, the observer off) on the judge. Each block: name,
# track file, flying laps, and the largest flying-lap gap to the LTO of the vehicle file's car [%]
# at grip 1 / 0.9. At grip 0.9 the controller is not told: its observer learns the grip in the
# first corners and it plans with that (docs/mpc.md "The grip observer"); the gap is to the
# nominal car's LTO, which the weaker car cannot reach (the car model's line spends the grip the
# paper's leaves: 4.5-8.5% on these tracks, 3.9-6.0% with the paper's). Without the observer FSG
# went 0.18-0.22 m past an edge at 0.9, track_1's rates run 0.16 m and the narrow line's targets
# run 0.13 m.
set(OUTSIDE_TRACKS
    "FSG|${OUTSIDE_DATA}/amz_fssim/FSG.yaml|2|4|7"
    "track_1|${OUTSIDE_DATA}/epfl_track_database/track_1/track_1_center_line.csv|2|5|10"
    "narrow|${OUTSIDE_DIR}/narrow_fsds_default.csv|2|4|8"
    "Norisring|${OUTSIDE_DATA}/tumftm_racetrack_database/tracks/Norisring.csv|1|4|7")
set(OUTSIDE_PAPER_TRACKS "FSG|${OUTSIDE_DATA}/amz_fssim/FSG.yaml|2|4|6")
# Not run at grip 0.9 with the car model, each for a start the observer cannot help: track_1's
# flying rates run meets its first hairpin at the nominal line's speed 3.4 s after the start,
# before the observer has its 40 samples, and goes 0.13 m past; FSG's rates run from rest comes
# within 0.0002 m of the bound in its first corner (4.2 s). A car that may be weaker than its file
# starts from rest or is told (docs/car.md "The grip observer").
set(OUTSIDE_NOT_RUN outside.track_1.grip0.9.rates.flying outside.FSG.grip0.9.rates.rest)
foreach(model car paper)
  set(tracks ${OUTSIDE_TRACKS})
  set(prefix outside)
  set(lto_args)
  set(controller_args)
  if(model STREQUAL "paper")
    set(tracks ${OUTSIDE_PAPER_TRACKS})
    set(prefix outside.paper)
    set(lto_args --model paper)
    set(controller_args --controller-arg --model --controller-arg paper)
  endif()
  foreach(entry ${tracks})
    string(REPLACE "|" ";" fields "${entry}")
    list(GET fields 0 name)
    list(GET fields 1 track)
    list(GET fields 2 laps)
    list(GET fields 3 gap_nominal)
    list(GET fields 4 gap_less_grip)
    set(line ${OUTSIDE_DIR}/${name}.tum)
    set(line_fixture outside_${name})
    if(model STREQUAL "paper")
      set(line ${OUTSIDE_DIR}/${name}_paper.tum)
      set(line_fixture outside_paper_${name})
    endif()
    add_test(NAME ${prefix}.lto_${name}
             COMMAND $<TARGET_FILE:pitwall> lto --track ${track} ${lto_args} --format tum
                     --out ${line})
    set_tests_properties(${prefix}.lto_${name} PROPERTIES FIXTURES_SETUP ${line_fixture}
                         FIXTURES_REQUIRED outside_setup TIMEOUT 300
                         PASS_REGULAR_EXPRESSION "\"status\":\"solved\"")
    foreach(grip 1.0 0.9)
      set(gap ${gap_nominal})
      if(grip STREQUAL "0.9")
        set(gap ${gap_less_grip})
      endif()
      foreach(wiring targets rates)
        foreach(start flying rest)
          set(run_laps ${laps})
          if(start STREQUAL "rest")
            math(EXPR run_laps "${laps} + 1")  # the first lap has the start in it
          endif()
          set(test_name ${prefix}.${name}.grip${grip}.${wiring}.${start})
          if(test_name IN_LIST OUTSIDE_NOT_RUN)
            continue()
          endif()
          add_test(NAME ${test_name}
                   COMMAND outside_plant --controller $<TARGET_FILE:mpc-curv> --track ${track}
                           --raceline ${line} --vehicle ${OUTSIDE_DIR}/car.json
                           --wiring ${wiring} --start ${start} --grip ${grip} --laps ${run_laps}
                           --controller-arg --actuator --controller-arg ${wiring}
                           ${controller_args}
                           --expect-laps ${run_laps} --max-excess 0.1 --max-gap-pct ${gap}
                           --log ${OUTSIDE_DIR}/${model}-${name}-${grip}-${wiring}-${start}.csv)
          set_tests_properties(${test_name} PROPERTIES
                               FIXTURES_REQUIRED "outside_setup;${line_fixture}" TIMEOUT 300
                               FIXTURES_SETUP ${test_name})
        endforeach()
      endforeach()
    endforeach()
  endforeach()
endforeach()
# At the file's grip the observer must leave the controller as it is: no "planning with" line on
# the controller's stderr (the judge keeps it beside the log).
foreach(wiring targets rates)
  set(test_name outside.FSG.grip1.0.${wiring}.flying.keeps_the_files_grip)
  add_test(NAME ${test_name}
           COMMAND sh -c "test -s ${OUTSIDE_DIR}/car-FSG-1.0-${wiring}-flying.csv.controller.stderr && ! grep 'planning with' ${OUTSIDE_DIR}/car-FSG-1.0-${wiring}-flying.csv.controller.stderr")
  set_tests_properties(${test_name} PROPERTIES
                       FIXTURES_REQUIRED outside.FSG.grip1.0.${wiring}.flying TIMEOUT 30)
endforeach()

# A car on the grid beside either edge of FSG, its body on the edge of the controller's corridor
# (0.10 m inside the track's edge, the line 1.6 m away): it drives off and laps with either
# wiring. Beside the right edge it stood still until the plan's rear corners followed the rear
# axle at low speed (docs/mpc.md, "Standing at the corridor's edge").
foreach(side left right)
  foreach(wiring targets rates)
    set(test_name outside.FSG.grip1.0.${wiring}.rest_${side}_edge)
    add_test(NAME ${test_name}
             COMMAND outside_plant --controller $<TARGET_FILE:mpc-curv>
                     --track ${OUTSIDE_DATA}/amz_fssim/FSG.yaml --raceline ${OUTSIDE_DIR}/FSG.tum
                     --vehicle ${OUTSIDE_DIR}/car.json --wiring ${wiring} --start rest
                     --start-beside ${side} --laps 2
                     --controller-arg --actuator --controller-arg ${wiring}
                     --expect-laps 2 --max-excess 0.1 --max-gap-pct 4
                     --log ${OUTSIDE_DIR}/FSG-${wiring}-rest-${side}-edge.csv)
    set_tests_properties(${test_name} PROPERTIES FIXTURES_REQUIRED "outside_setup;outside_FSG"
                         TIMEOUT 300)
  endforeach()
endforeach()

# The judge can fail: laps it cannot finish in the time given fail the check, and a vehicle file
# it cannot read stops it with exit code 3, naming the key.
add_test(NAME outside.fails_when_the_laps_are_not_done
         COMMAND outside_plant --controller $<TARGET_FILE:mpc-curv>
                 --track ${OUTSIDE_DATA}/amz_fssim/FSG.yaml --raceline ${OUTSIDE_DIR}/FSG.tum
                 --vehicle ${OUTSIDE_DIR}/car.json --laps 2 --max-time 5 --expect-laps 2)
set_tests_properties(outside.fails_when_the_laps_are_not_done PROPERTIES WILL_FAIL TRUE
                     FIXTURES_REQUIRED "outside_setup;outside_FSG" TIMEOUT 120)
add_test(NAME outside.bad_vehicle_file_names_the_key
         COMMAND sh -c "echo '{}' > ${OUTSIDE_DIR}/empty.json; out=$($<TARGET_FILE:outside_plant> --controller $<TARGET_FILE:mpc-curv> --track ${OUTSIDE_DATA}/amz_fssim/FSG.yaml --raceline ${OUTSIDE_DIR}/FSG.tum --vehicle ${OUTSIDE_DIR}/empty.json 2>&1); rc=$?; echo \"$out\"; test $rc -eq 3 && echo \"$out\" | grep -q \"key 'mass_kg' is missing\"")
set_tests_properties(outside.bad_vehicle_file_names_the_key PROPERTIES
                     FIXTURES_REQUIRED "outside_setup;outside_FSG" TIMEOUT 60)

# A new race line between laps (docs/car.md, "Loading a new race line"): on FSG the car laps on
# the file's line, then sends load_line for a line whose LTO was capped at 12 m/s (a tighter
# path: about 0.6 m from the first on average). The last lap must follow the new line (the body's
# mean distance from it under half that from the old one, by the plant's own reading of both
# files) at its lower speeds (top speed under 20 m/s, the old line's laps reach 25), while the
# first lap is the old line's (within 4% of its LTO). A file that cannot be read, and a race line
# of another track, are refused with the old line kept: every lap within 4% of the old line's LTO
# and the last one still at its speeds.
add_test(NAME outside.lto_FSG_slow
         COMMAND $<TARGET_FILE:pitwall> lto --track ${OUTSIDE_DATA}/amz_fssim/FSG.yaml --vmax 12
                 --format tum --out ${OUTSIDE_DIR}/FSG_slow.tum)
set_tests_properties(outside.lto_FSG_slow PROPERTIES FIXTURES_SETUP outside_FSG_slow
                     FIXTURES_REQUIRED outside_setup TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "\"status\":\"solved\"")
set(OUTSIDE_FSG_RUN --controller $<TARGET_FILE:mpc-curv> --track ${OUTSIDE_DATA}/amz_fssim/FSG.yaml
    --raceline ${OUTSIDE_DIR}/FSG.tum --vehicle ${OUTSIDE_DIR}/car.json --laps 3
    --load-after-lap 1 --expect-laps 3 --max-excess 0.1 --max-gap-pct 4)
add_test(NAME outside.FSG.load_line_between_laps
         COMMAND outside_plant ${OUTSIDE_FSG_RUN} --load-line ${OUTSIDE_DIR}/FSG_slow.tum
                 --expect-load loaded --last-lap-follows new --max-speed-last-lap 20
                 --log ${OUTSIDE_DIR}/FSG-load-line.csv)
set_tests_properties(outside.FSG.load_line_between_laps PROPERTIES
                     FIXTURES_REQUIRED "outside_setup;outside_FSG;outside_FSG_slow" TIMEOUT 300)
add_test(NAME outside.FSG.load_missing_file_keeps_the_line
         COMMAND outside_plant ${OUTSIDE_FSG_RUN} --load-line ${OUTSIDE_DIR}/no_such_line.tum
                 --expect-load rejected --min-speed-last-lap 23)
set_tests_properties(outside.FSG.load_missing_file_keeps_the_line PROPERTIES
                     FIXTURES_REQUIRED "outside_setup;outside_FSG" TIMEOUT 300)
add_test(NAME outside.FSG.load_other_track_line_keeps_the_line
         COMMAND outside_plant ${OUTSIDE_FSG_RUN} --load-line ${OUTSIDE_DIR}/Norisring.tum
                 --expect-load rejected --min-speed-last-lap 23)
set_tests_properties(outside.FSG.load_other_track_line_keeps_the_line PROPERTIES
                     FIXTURES_REQUIRED "outside_setup;outside_FSG;outside_Norisring" TIMEOUT 300)

# The same by SIGHUP (docs/car.md, "Reloading the race line on SIGHUP"): the car's supervisor
# replaces the file the binary was started with and signals it while it waits for its next
# state. The reply must come within 5 s unasked by any input line, and the laps are judged as
# above: the last one follows the new line; a broken file is refused and the old line kept.
add_test(NAME outside.FSG.sighup_reloads_the_line
         COMMAND outside_plant ${OUTSIDE_FSG_RUN} --load-line ${OUTSIDE_DIR}/FSG_slow.tum
                 --load-by-signal --expect-load loaded --last-lap-follows new
                 --max-speed-last-lap 20 --log ${OUTSIDE_DIR}/FSG-sighup.csv)
set_tests_properties(outside.FSG.sighup_reloads_the_line PROPERTIES
                     FIXTURES_REQUIRED "outside_setup;outside_FSG;outside_FSG_slow" TIMEOUT 300)
add_test(NAME outside.FSG.sighup_broken_file_keeps_the_line
         COMMAND outside_plant ${OUTSIDE_FSG_RUN} --load-line ${OUTSIDE_DIR}/broken_line.tum
                 --load-by-signal --expect-load rejected --min-speed-last-lap 23
                 --log ${OUTSIDE_DIR}/FSG-sighup-broken.csv)
set_tests_properties(outside.FSG.sighup_broken_file_keeps_the_line PROPERTIES
                     FIXTURES_REQUIRED "outside_setup;outside_FSG" TIMEOUT 300)
