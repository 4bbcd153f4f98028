#!/usr/bin/env bash
# Issue 26's closed loop on every FS-size closed track of the shared data (FSG, thin, the 16 EPFL
# centre lines and cone maps, small_track, FSDS_Training, droneport), on the default levels (the
# car model at both): each track's LTO line, then one flying lap on the full plant (noise seed 1)
# with each wiring of the car (integrated rates, angle and torque targets). Fails when a run does
# not complete its lap, goes more than 0.1 m past an edge, a line point leaves the controller's
# corridor, a lap is more than 6% over its LTO (the worst is +4.6%), or the targets wiring is more
# than 1.5% slower than the rates one (the most is +1.0%; with the paper's model at both levels
# it was within 0.5% everywhere, issue 26). No exit is allowed: track_5's cone map, whose line
# starts in a braking zone, left in its first corner with rates (0.105 m, 1.7 s after the start)
# while the flying start put the car there at cruise throttle (docs/mpc.md "The flying start's
# command"). The laps are simulated time, so the result does not depend on the machine's load.
# The F1 circuits are the benchmark's (tests/bench/closed_loop_suite.sh).
#   tests/cli/closed_loop_fs_tracks_test.sh SOURCE_DIR BUILD_DIR DATA_DIR
set -uo pipefail
src=$1
build=$2
export SUITE_DATA=$3/tracks
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src" || exit 2
tracks="amz_fssim/FSG.yaml amz_fssim/thin.yaml epfl_track_database/*/*_center_line.csv
  epfl_track_database/*/*_cones.csv eufs_sim_qut/small_track.csv eufs_sim_qut/FSDS_Training.csv
  fsds/track_droneport.csv"
SUITE_TRACKS="$(echo $tracks)" SUITE_ACTUATORS="rates targets" \
  tests/bench/closed_loop_suite.sh "$build" "$work" full >"$work/suite.tsv" 2>"$work/suite.err"
cat "$work/suite.tsv"
# Columns: track length lto clearance actuator start status lap gap lap1 excess solve (3)
# off_track_s
awk -F'\t' '
  NR == 1 { next }
  {
    runs++
    if ($7 != "completed") { print "FAIL " $1 " (" $5 "): " $7 " at s = " $15 " m"; bad++ }
    if ($11 + 0 > 0.1) { print "FAIL " $1 " (" $5 "): " $11 " m past an edge"; bad++ }
    if ($4 != "-" && $4 + 0 < 0) { print "FAIL " $1 ": the line leaves the corridor by " (-$4) " m"; bad++ }
    if ($9 != "-" && $9 + 0 > 6) { print "FAIL " $1 " (" $5 "): +" $9 "% over its LTO"; bad++ }
    if ($5 == "rates") rates[$1] = $8
    if ($5 == "targets") targets[$1] = $8
  }
  END {
    for (t in targets) {
      if (!(t in rates) || rates[t] == "-" || targets[t] == "-") continue
      ratio = targets[t] / rates[t] - 1
      if (ratio > 0.015) { printf "FAIL %s: targets %.3f s against rates %.3f s (%+.2f%%)\n", t, targets[t], rates[t], 100 * ratio; bad++ }
    }
    if (runs != 42) { print "FAIL: " runs " runs, expected 21 tracks x 2 wirings"; bad++ }
    if (bad) exit 1
    print runs " of " runs " runs lap within 0.1 m of the edges, within 6% of their LTO, targets within 1.5% of rates"
  }' "$work/suite.tsv" || { tail -20 "$work/suite.err"; exit 1; }
