#!/usr/bin/env bash
# The paper's three controllers (its Table II set-up) on FSG, each on both plants, from a flying
# start: (1) centre line, no terminal bound, T = 80; (2) race line, no terminal bound, T = 80;
# (3) race line with the terminal bound from the LTO profile, T = 40. One tab-separated row per
# controller and plant on stdout: lap times, best lap against the LTO, largest edge excess.
#   tests/bench/three_controllers.sh [BUILD_DIR] [LAPS] [TRACK]
# defaults: build, 3 laps, ../shared/data/tracks/amz_fssim/FSG.yaml. The LTO line is the default
# `pitwall lto` solve (the default scheme and grid), written to a temporary folder. MODEL=car plans
# with the car model at both levels (`--model car` for the LTO and the controllers; default paper);
# START=rest starts every controller from rest (default flying: on the race line at its speed).
# SEED=N sets the full plant's noise seed (default 1). T80_QP_CAP=N gives the two T = 80
# controllers a per-step QP cap of N (default: `pitwall sim`'s 24, sized for T = 40; 48 is twice
# the iterations for twice the stages, and on FSG the same laps as no cap; docs/mpc.md "The
# paper's three controllers from rest").
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
laps=${2:-3}
track=${3:-../shared/data/tracks/amz_fssim/FSG.yaml}
pitwall="$build/bin/pitwall"
model=${MODEL:-paper}
start=${START:-flying}
seed=${SEED:-1}
t80_cap=${T80_QP_CAP:+--qp-cap $T80_QP_CAP}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

lto=$("$pitwall" lto --track "$track" --model "$model" --out "$work/line.csv" | tail -1)
[ "$(jq -r .status <<<"$lto")" = solved ] || {
  echo "three_controllers: LTO not solved: $lto" >&2
  exit 1
}
lto_lap=$(jq -r .lap_time_s <<<"$lto")

declare -A controller_args=(
  [1]="--reference centerline --no-terminal --horizon 80 $t80_cap"
  [2]="--no-terminal --horizon 80 $t80_cap"
  [3]=""
)
printf 'controller\tplant\tstatus\tlap_times_s\tbest_vs_lto_pct\tmax_edge_excess_m\tsolve_median_ms\n'
for plant in full model; do
  for c in 1 2 3; do
    read -r -a extra <<<"${controller_args[$c]}"
    # A controller that leaves the track exits 1 with its JSON still on stdout.
    sim=$("$pitwall" sim --track "$track" --raceline "$work/line.csv" --plant "$plant" \
      --laps "$laps" --start "$start" --model "$model" --seed "$seed" "${extra[@]}" | tail -1) || true
    jq -r --arg c "$c" --arg plant "$plant" --argjson lto "$lto_lap" '[$c, $plant, .status,
        (.lap_times_s | map(. * 1000 | round / 1000 | tostring) | join(" / ")),
        (if (.lap_times_s | length) > 0
         then ((.lap_times_s | min) / $lto - 1) * 1000 | round / 10 else "-" end),
        (.max_track_violation_m | . * 1000 | round / 1000),
        (.solve_ms.median | . * 100 | round / 100)] | @tsv' <<<"$sim"
  done
done
echo "LTO lap: $lto_lap s ($(jq -r .scheme <<<"$lto"), $(jq -r .nodes <<<"$lto") nodes)" >&2
