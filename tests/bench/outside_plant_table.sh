#!/usr/bin/env bash
# The outside plant's table (tests/car/outside_plant/): mpc-curv driven through its NDJSON
# protocol by a car written outside the project, on FSG, an EPFL centre line, a narrow (3 m)
# line made from an EPFL centre line, and an F1 circuit; both wirings (angle/torque targets,
# integrated rates), flying and standing starts, the nominal grip and 10% less. One
# tab-separated row per run on stdout.
#   tests/bench/outside_plant_table.sh [BUILD_DIR] [WORK_DIR] [CONTROLLER] [PITWALL]
# defaults: build, a temp dir, BUILD_DIR/bin/mpc-curv, BUILD_DIR/bin/pitwall (the LTO and the
# default car; pass an older build's binaries to measure "before"). The judge is always
# BUILD_DIR/bin/outside_plant. A WORK_DIR that already holds a race line reuses it.
# OUTSIDE_LAPS (3), OUTSIDE_TRACKS (the four names below), OUTSIDE_ARGS (extra judge options)
# and LTO_ARGS (extra `pitwall lto` options; the paper's pair: LTO_ARGS="--model paper"
# OUTSIDE_ARGS="--controller-arg --model --controller-arg paper") change the runs; OUTSIDE_MATCH_ACTUATOR=1 (the default) tells mpc-curv the wiring
# (--actuator), 0 runs it with its defaults (a binary from before the option).
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
work=${2:-$(mktemp -d)}
controller=${3:-$build/bin/mpc-curv}
pitwall=${4:-$build/bin/pitwall}
judge=$build/bin/outside_plant
laps=${OUTSIDE_LAPS:-3}
read -r -a extra <<<"${OUTSIDE_ARGS:-}"
read -r -a lto_args <<<"${LTO_ARGS:-}"
data=../shared/data/tracks
mkdir -p "$work"
"$pitwall" vehicle default >"$work/car.json"
# The narrow line: an EPFL centre line with both widths set to 1.5 m (a 3 m track).
tests/car/outside_plant/make_narrow_track.sh \
  "$data/epfl_track_database/fsds_default/fsds_default_center_line.csv" "$work/narrow_fsds_default.csv"

declare -A track_of=(
  [FSG]="$data/amz_fssim/FSG.yaml"
  [track_1]="$data/epfl_track_database/track_1/track_1_center_line.csv"
  [narrow]="$work/narrow_fsds_default.csv"
  [Norisring]="$data/tumftm_racetrack_database/tracks/Norisring.csv"
)
names=(${OUTSIDE_TRACKS:-FSG track_1 narrow Norisring})

printf 'track\tgrip\twiring\tstart\tstatus\tlto_lap_s\tlaps_s\tgaps_pct\tmax_excess_m\tfirst_off_s\tfallbacks\tsteer_step_rms_rad\tsteer_zigzag_rad\tfirst_reply_ms\treply_median_ms\treply_max_ms\n'
for name in "${names[@]}"; do
  track=${track_of[$name]}
  line="$work/$name.tum"
  if [ ! -s "$line" ]; then
    "$pitwall" lto --track "$track" "${lto_args[@]}" --format tum --out "$line" | tail -1 >"$line.lto.json"
  fi
  if [ ! -s "$line" ]; then
    printf '%s\t-\t-\t-\tlto_failed\n' "$name"
    continue
  fi
  for grip in 1.0 0.9; do
    for wiring in targets rates; do
      for start in flying rest; do
        match=()
        [ "${OUTSIDE_MATCH_ACTUATOR:-1}" = 1 ] &&
          match=(--controller-arg --actuator --controller-arg "$wiring")
        out=$("$judge" --controller "$controller" --track "$track" --raceline "$line" \
          --vehicle "$work/car.json" --wiring "$wiring" --start "$start" --grip "$grip" \
          --laps "$laps" --log "$work/$name-$grip-$wiring-$start.csv" "${match[@]}" \
          "${extra[@]}" | tail -1)
        jq -r --arg name "$name" '[$name, .grip, .wiring, .start, .status, .lto_lap_s,
            (.lap_times_s | map(. * 1000 | round / 1000) | join("/")),
            (.gaps_pct | map(. * 10 | round / 10) | join("/")),
            (.max_excess_m * 1000 | round / 1000),
            (if .first_off_time_s == null then "-" else (.first_off_time_s * 100 | round / 100) end),
            .modes.fallback, (.steering_step_rms_rad * 1000 | round / 1000),
            (.steering_zigzag_rad * 1000 | round / 1000),
            (.reply_ms.first * 100 | round / 100), (.reply_ms.median * 100 | round / 100),
            (.reply_ms.max * 100 | round / 100)] | @tsv' <<<"$out"
      done
    done
  done
done
