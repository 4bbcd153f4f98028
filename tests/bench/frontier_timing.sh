#!/usr/bin/env bash
# Frontier jobs through a real pitwall-server with --workers 2 (tests/bench/README.md
# "Frontiers"): the wall time from POST /v1/jobs to the frontier's final event over --repeat runs
# (a fresh server per run), median and worst, with the load average before each run and the CPU
# seconds of the server and its workers; per run whether the lap times fall with the budget, and
# the largest relative gap between a point's seconds per kWh and the central difference of its
# neighbours (on the benchmark's coarse spacing this measures the spacing as much as the
# multiplier: the test frontier_test.cpp checks 2% at 1% spacing).
#   tests/bench/frontier_timing.sh [--repeat 3] [--energy 0.04:0.07:11] [--track FILE]
# The default range is FSG's: its free lap takes 0.0698 kWh with the default car (80 kW) on the
# default model, car (0.0747 on paper), so budgets from 0.04 to 0.07 kWh bind at every point but
# the last. (The issue's 0.15:0.40 was written for a longer lap: on FSG no budget of it binds.)
# "monotone" allows 1e-5 s between neighbours: where a budget does not bind, two solves of the
# same free lap differ by Ipopt's tolerance (2.4e-6 s on FSG).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${PITWALL_BIN:-$here/../../build/bin}
track=${PITWALL_FSG:-$here/../../../shared/data/tracks/amz_fssim/FSG.yaml}
repeat=3
energy=0.04:0.07:11
while [ $# -gt 0 ]; do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --energy) energy=$2; shift 2 ;;
    --track) track=$2; shift 2 ;;
    *) echo "usage: $0 [--repeat N] [--energy FROM:TO:POINTS] [--track FILE]" >&2; exit 2 ;;
  esac
done
IFS=: read -r from to points <<< "$energy"
work=$(mktemp -d)
pid=""
cleanup() { [ -n "$pid" ] && kill "$pid" 2> /dev/null; wait 2> /dev/null; rm -rf "$work"; }
trap cleanup EXIT

. "$here/bench_server.sh"

times=()
for run in $(seq "$repeat"); do
  start_server "$track"
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  cpu0=$(cpu_seconds)
  t0=$(date +%s.%N)
  id=$(curl -sf -H 'Content-Type: application/json' \
    -d "{\"type\":\"frontier\",\"track_id\":1,\"options\":{\"energy\":{\"from\":$from,\"to\":$to,\"points\":$points}}}" \
    "$url/v1/jobs" | jq .id)
  curl -sfN "$url/v1/jobs/$id/events" > /dev/null
  t1=$(date +%s.%N)
  sleep 0.3  # the supervisor reaps the last worker within a poll
  cpu=$(echo "$(cpu_seconds) - $cpu0" | bc -l)
  state=$(curl -sf "$url/v1/jobs/$id" | jq -r .state)
  wall=$(echo "$t1 - $t0" | bc -l)
  times+=("$wall")
  curl -sf "$url/v1/jobs/$id/result" > "$work/table.json"
  jq -c --arg load "$load" --argjson run "$run" --arg state "$state" \
    --argjson wall "$wall" --argjson cpu "$cpu" '
    [.points[] | select(.state == "solved")] as $s
    | {frontier: "\(.params[0].values[0]):\(.params[0].values[-1]):\(.total)", run: $run,
       state: $state, wall_s: $wall, cpu_s: $cpu, load_before: $load, solved: .solved,
       points: .total,
       iterations: [.points[].iterations],
       monotone: ([range(1; $s | length) | $s[.].lap_time_s <= $s[. - 1].lap_time_s + 1e-5] | all),
       max_slope_gap: ([range(1; ($s | length) - 1) as $i
         | (($s[$i + 1].lap_time_s - $s[$i - 1].lap_time_s)
            / ($s[$i + 1].values.energy_per_lap_kwh - $s[$i - 1].values.energy_per_lap_kwh)) as $fd
         | (($s[$i].seconds_per_kwh - $fd) / $fd | fabs)] | max)}' "$work/table.json"
  kill "$pid"; wait "$pid" 2> /dev/null || true; pid=""
done
sorted=$(printf '%s\n' "${times[@]}" | sort -g)
median=$(sed -n "$(( (repeat + 1) / 2 ))p" <<< "$sorted")
worst=$(tail -n 1 <<< "$sorted")
echo "{\"frontier\":\"$energy\",\"runs\":$repeat,\"median_wall_s\":$median,\"worst_wall_s\":$worst,\"nproc\":$(nproc)}"
