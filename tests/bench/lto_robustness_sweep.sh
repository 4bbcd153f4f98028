#!/usr/bin/env bash
# Robustness sweep of the LTO: every closed track of tests/regress/shared_tracks.json, with the
# default car at every grip D (both axles) and mass in the lists, at the default grid and at half
# its nodes. One TSV row per solve on stdout; a summary of the failures on stderr; exit 1 when
# any case did not solve.
#   tests/bench/lto_robustness_sweep.sh [--grip "1.2 1.4 1.6 1.8"] [--mass "150 190 230"]
#        [--grids "1 0.5"] [--tracks REGEX] [--scheme S] [BUILD_DIR]
set -uo pipefail
cd "$(dirname "$0")/../.."
grips="1.2 1.4 1.6 1.8"
masses="150 190 230"
grids="1 0.5"
filter="."
scheme=hermite-simpson
while [ $# -gt 0 ]; do
  case "$1" in
    --grip) grips=$2; shift 2 ;;
    --mass) masses=$2; shift 2 ;;
    --grids) grids=$2; shift 2 ;;
    --tracks) filter=$2; shift 2 ;;
    --scheme) scheme=$2; shift 2 ;;
    *) break ;;
  esac
done
build=${1:-build}
pitwall="$build/bin/pitwall"
data=../shared/data/tracks
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mapfile -t tracks < <(jq -r '.cases[].track' tests/regress/shared_tracks.json | grep -E "$filter")

printf 'track\tD\tmass_kg\tgrid\tnodes\tstatus\tlap_time_s\titerations\tsolve_time_s\tmax_path_accel_excess\tmessage\n'
failures=0
total=0
for rel in "${tracks[@]}"; do
  track=$data/$rel
  default_nodes=$("$pitwall" lto --track "$track" --scheme "$scheme" --max-iter 1 --out "$work/x.csv" 2>/dev/null | tail -1 | jq -r '.nodes')
  for D in $grips; do
    for m in $masses; do
      car="$work/car_${D}_${m}.json"
      [ -f "$car" ] || "$pitwall" vehicle default |
        jq --argjson D "$D" --argjson m "$m" '.tire_front.D = $D | .tire_rear.D = $D | .mass_kg = $m | .name = "sweep"' > "$car"
      for g in $grids; do
        nodes=$(awk -v n="$default_nodes" -v g="$g" 'BEGIN { k = int((n + 1) * g + 0.5) - 1; if (k < 10) k = 10; print k }')
        json=$("$pitwall" lto --track "$track" --vehicle "$car" --scheme "$scheme" --nodes "$nodes" --out "$work/line.csv" 2>/dev/null | tail -1)
        total=$((total + 1))
        status=$(jq -r '.status // "error"' <<<"$json")
        [ "$status" = solved ] || failures=$((failures + 1))
        jq -r --arg t "$rel" --arg D "$D" --arg m "$m" --arg g "$g" --arg n "$nodes" \
          '[$t, $D, $m, $g, $n, (.status // "error"), (.lap_time_s // "-"), (.iterations // "-"),
            (.solve_time_s // "-"), (.max_path_accel_excess // "-"), (.message // .detail // "")] | @tsv' <<<"$json"
      done
    done
  done
done
echo "sweep: $failures of $total cases did not solve" >&2
[ "$failures" -eq 0 ]
