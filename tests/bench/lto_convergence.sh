#!/usr/bin/env bash
# Grid-convergence study of the LTO: solves each track at several node spacings with one scheme
# and prints one TSV row per solve (lap time, consistency figure, solve time, iterations).
#   tests/bench/lto_convergence.sh [--scheme S] [--spacings "0.25 0.5 1 2"] [--no-refine]
#                                  [--model paper|car] [--pitwall BIN] TRACK...
# A spacing "default" is the scheme's default grid, "4x" four times its intervals.
# docs/lto.md shows the study that chose the default spacing.
set -euo pipefail
scheme=hermite-simpson
spacings="0.25 0.5 1 2 3 4"
pitwall=build/bin/pitwall
refine=()
model=paper
while [ $# -gt 0 ]; do
  case "$1" in
    --scheme) scheme=$2; shift 2 ;;
    --spacings) spacings=$2; shift 2 ;;
    --pitwall) pitwall=$2; shift 2 ;;
    --no-refine) refine=(--no-refine); shift ;;
    --model) model=$2; shift 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: $0 [--scheme S] [--spacings LIST] [--pitwall BIN] TRACK..." >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf 'track\tmodel\tscheme\tspacing_m\tnodes\tstatus\tlap_time_s\tmax_path_accel_excess\tmax_path_accel_mps2\tsolve_time_s\titerations\n'
for track in "$@"; do
  length=$("$pitwall" track info "$track" | jq -r .length_m)
  default_nodes=$({ "$pitwall" lto --track "$track" --scheme "$scheme" --max-iter 1 --out "$out/x.csv" 2>/dev/null || true; } | tail -1 | jq -r .nodes)
  for h in $spacings; do
    case "$h" in
      default) nodes=$default_nodes ;;
      4x) nodes=$((4 * (default_nodes + 1) - 1)) ;;
      *) nodes=$(awk -v L="$length" -v h="$h" 'BEGIN { n = int(L / h + 0.999999) - 1; if (n < 10) n = 10; print n }') ;;
    esac
    json=$("$pitwall" lto --track "$track" --scheme "$scheme" --nodes "$nodes" --model "$model" "${refine[@]}" --out "$out/line.csv" 2>/dev/null | tail -1) || true
    jq -r --arg t "$(basename "$track")" --arg h "$h" \
      '[$t, .model // "-", .scheme // "-", $h, .nodes // "-", .status, .lap_time_s, .max_path_accel_excess, .max_path_accel_mps2, .solve_time_s, .iterations] | @tsv' <<< "$json"
  done
done
