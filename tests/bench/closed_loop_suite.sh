#!/usr/bin/env bash
# MPC-Curv (race line + terminal bound, T = 40: the paper's controller (3)) in closed loop on every
# closed track of the shared data set: the LTO race line first, then one flying lap in the
# simulator. One tab-separated row per track, actuator and start on stdout (a track whose LTO
# fails says so).
#   tests/bench/closed_loop_suite.sh [BUILD_DIR] [WORK_DIR] [PLANT] [PLANT_VEHICLE]
# defaults: build, a temp dir, plant full (or model), the controller's own car. A WORK_DIR that
# already holds a track's race line (and its LTO summary) is reused: the LTO is not solved again.
# SUITE_TRACKS="amz_fssim/FSG.yaml ..." replaces the track list; SIM_ARGS="--grip-scale 0.9" adds
# options to every `pitwall sim`, LTO_ARGS="--model car" to every `pitwall lto`; SUITE_DATA is the tracks' folder (default
# ../shared/data/tracks). SUITE_ACTUATORS="rates targets" runs each track with each actuator
# (`pitwall sim --actuator`, default rates); SUITE_STARTS="flying rest" from each start (default
# flying). From rest the run is two laps: lap_s is the second (flying) one, lap1_s the
# first, with the start in it.
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
work=${2:-$(mktemp -d)}
plant=${3:-full}
plant_vehicle=${4:-}
mkdir -p "$work"
sim_args=(--plant "$plant")
[ -n "$plant_vehicle" ] && sim_args+=(--plant-vehicle "$plant_vehicle")
if [ -n "${SIM_ARGS:-}" ]; then
  read -r -a extra <<<"$SIM_ARGS"
  sim_args+=("${extra[@]}")
fi
lto_args=()
if [ -n "${LTO_ARGS:-}" ]; then read -r -a lto_args <<<"$LTO_ARGS"; fi
data=${SUITE_DATA:-../shared/data/tracks}
pitwall="$build/bin/pitwall"

# FS-sized tracks first, the F1 circuits (10-70 s of LTO each) last.
tracks=(
  amz_fssim/FSG.yaml amz_fssim/thin.yaml
  epfl_track_database/*/*_center_line.csv epfl_track_database/*/*_cones.csv
  eufs_sim_qut/small_track.csv eufs_sim_qut/FSDS_Training.csv fsds/track_droneport.csv
  tumftm_global_racetrajectory_optimization/rounded_rectangle.csv
  tumftm_global_racetrajectory_optimization/handling_track.csv
  tumftm_global_racetrajectory_optimization/modena_2019.csv
  tumftm_global_racetrajectory_optimization/berlin_2018.csv
  mpcc_liniger/fullsize_track.json
  tumftm_racetrack_database/tracks/*.csv
)
if [ -n "${SUITE_TRACKS:-}" ]; then read -r -a tracks <<<"$SUITE_TRACKS"; fi

read -r -a actuators <<<"${SUITE_ACTUATORS:-rates}"
read -r -a starts <<<"${SUITE_STARTS:-flying}"

printf 'track\tlength_m\tlto_lap_s\tcorridor_clearance_m\tactuator\tstart\tstatus\tlap_s\tgap_pct\tlap1_s\tmax_violation_m\tsolve_median_ms\tsolve_p99_ms\tsolve_max_ms\toff_track_s_m\n'
for rel in "${tracks[@]}"; do
  for track in $data/$rel; do
    name=${track#"$data/"}
    line="$work/$(echo "$name" | tr '/' '_').csv"
    if [ -s "$line" ] && [ -s "$line.lto.json" ]; then
      lto=$(cat "$line.lto.json")
    else
      lto=$("$pitwall" lto --track "$track" "${lto_args[@]}" --out "$line" | tail -1)
      echo "$lto" >"$line.lto.json"
    fi
    if [ "$(jq -r .status <<<"$lto")" != solved ]; then
      printf '%s\t-\t-\t-\t-\t-\tlto_%s\t-\t-\t-\t-\t-\t-\t-\t-\n' "$name" "$(jq -r .status <<<"$lto")"
      continue
    fi
    for actuator in "${actuators[@]}"; do
      for start in "${starts[@]}"; do
        laps=1
        [ "$start" = rest ] && laps=2
        sim=$("$pitwall" sim --track "$track" --raceline "$line" "${sim_args[@]}" \
          --actuator "$actuator" --start "$start" --laps "$laps" --max-time 900 | tail -1)
        jq -r --argjson lto "$lto" --arg name "$name" --argjson laps "$laps" '
          def ms: . * 1000 | round / 1000;
          [$name, ($lto.track_length_m | . * 10 | round / 10), ($lto.lap_time_s | ms),
           (($lto.min_corridor_clearance_m // null) | if . == null then "-" else ms end),
           .actuator, (if $laps == 2 then "rest" else "flying" end), .status,
           (if (.lap_times_s | length) >= $laps then (.lap_times_s[$laps - 1] | ms) else "-" end),
           (if (.lap_times_s | length) >= $laps
            then ((.lap_times_s[$laps - 1] / $lto.lap_time_s - 1) * 1000 | round / 10) else "-" end),
           (if $laps == 2 and (.lap_times_s | length) > 0 then (.lap_times_s[0] | ms) else "-" end),
           (.max_track_violation_m | ms),
           (.solve_ms.median | . * 100 | round / 100), (.solve_ms.p99 | . * 100 | round / 100),
           (.solve_ms.max | . * 100 | round / 100),
           ((.off_track.s_m // null) | if . == null then "-" else . * 10 | round / 10 end)] | @tsv' <<<"$sim"
      done
    done
  done
done
