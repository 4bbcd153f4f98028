#!/usr/bin/env bash
# Sweep jobs through a real pitwall-server with --workers 2 (tests/bench/README.md "Sweeps"): the
# wall time from POST /v1/jobs to the sweep's final event, over --repeat runs of each sweep (a
# fresh server per run, so nothing is cached), median and worst, with the load average before
# each run, and the CPU seconds the server and its workers spent on the sweep (cpu_s: on an idle
# 2-core machine the wall time is about cpu_s / 2 plus the chains' imbalance), and of the worker
# processes their CPU time and the time they were runnable but waited for a core
# (workers_runqueue_wait_s, summed over the workers: on a loaded machine that, not sleeping, is
# what the wall time beyond cpu_s / 2 is made of); then every point
# of the last run against a cold solve of the same car
# (bench_lto_sweep's cold_lap_time_s, an in-process solveLto per point).
#   tests/bench/sweep_timing.sh [--repeat 3] [--sweep 'mass_kg=150:250:11'] ...
# Default sweeps: the issue's two, an 11-point mass sweep and a 7 x 7 grip x mass sweep on FSG.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${PITWALL_BIN:-$here/../../build/bin}
fsg=${PITWALL_FSG:-$here/../../../shared/data/tracks/amz_fssim/FSG.yaml}
repeat=3
sweeps=()
while [ $# -gt 0 ]; do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --sweep) sweeps+=("$2"); shift 2 ;;
    *) echo "usage: $0 [--repeat N] [--sweep 'KEY=A:B:N[ KEY=A:B:N]']..." >&2; exit 2 ;;
  esac
done
[ ${#sweeps[@]} -gt 0 ] || sweeps=('mass_kg=150:250:11' 'tire_front.D=1.2:1.8:7 mass_kg=150:250:7')
work=$(mktemp -d)
pid=""
cleanup() { [ -n "$pid" ] && kill "$pid" 2> /dev/null; wait 2> /dev/null; rm -rf "$work"; }
trap cleanup EXIT

. "$here/bench_server.sh"

for sweep in "${sweeps[@]}"; do
  params=$(for p in $sweep; do
    key=${p%%=*} range=${p#*=}
    IFS=: read -r from to n <<< "$range"
    printf '{"name":"%s","from":%s,"to":%s,"points":%s}\n' "$key" "$from" "$to" "$n"
  done | jq -sc .)
  times=()
  for run in $(seq "$repeat"); do
    start_server "$fsg"
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    cpu0=$(cpu_seconds)
    t0=$(date +%s.%N)
    id=$(curl -sf -H 'Content-Type: application/json' \
      -d "{\"type\":\"sweep\",\"track_id\":1,\"options\":{\"params\":$params}}" "$url/v1/jobs" | jq .id)
    # While the stream is open: every 0.1 s the scheduler's figures of each worker process
    # (/proc/PID/schedstat: CPU time, time runnable but waiting for a core), the last sample
    # of each kept (so up to 0.1 s of a worker's end is missed).
    curl -sfN "$url/v1/jobs/$id/events" > /dev/null &
    stream=$!
    declare -A sched=()
    while kill -0 "$stream" 2> /dev/null; do
      for child in $(pgrep -P "$pid"); do
        s=$(cat "/proc/$child/schedstat" 2> /dev/null) && sched[$child]=$s
      done
      sleep 0.1
    done
    wait "$stream" || true
    t1=$(date +%s.%N)
    worker_cpu=0 worker_queue=0 workers=0
    for child in "${!sched[@]}"; do
      read -r on_cpu queued _ <<< "${sched[$child]}"
      worker_cpu=$(echo "$worker_cpu + $on_cpu / 1000000000" | bc -l)
      worker_queue=$(echo "$worker_queue + $queued / 1000000000" | bc -l)
      workers=$((workers + 1))
    done
    unset sched
    sleep 0.3  # the supervisor reaps the last worker within a poll
    cpu=$(echo "$(cpu_seconds) - $cpu0" | bc -l)
    state=$(curl -sf "$url/v1/jobs/$id" | jq -r .state)
    model=$(curl -sf "$url/v1/jobs/$id" | jq -r .options.model)
    wall=$(echo "$t1 - $t0" | bc -l)
    times+=("$wall")
    curl -sf "$url/v1/jobs/$id/result" > "$work/table.json"
    printf '{"sweep":"%s","run":%d,"state":"%s","wall_s":%s,"cpu_s":%s,"worker_processes":%d,"workers_cpu_s":%.2f,"workers_runqueue_wait_s":%.2f,"load_before":"%s","solved":%s,"points":%s}\n' \
      "$sweep" "$run" "$state" "$wall" "$cpu" "$workers" "$worker_cpu" "$worker_queue" "$load" \
      "$(jq .solved "$work/table.json")" "$(jq .total "$work/table.json")"
    kill "$pid"; wait "$pid" 2> /dev/null || true; pid=""
  done
  sorted=$(printf '%s\n' "${times[@]}" | sort -g)
  median=$(sed -n "$(( (repeat + 1) / 2 ))p" <<< "$sorted")
  worst=$(tail -n 1 <<< "$sorted")
  # Every point of the last run against a cold solve of its car, with the job's model (the
  # bench's own default is the library's, the paper's).
  bench_args=(--model "$model")
  for p in $sweep; do bench_args+=(--param "$p"); done
  "$bin/bench_lto_sweep" "${bench_args[@]}" "$fsg" > "$work/cold.jsonl" || true
  worst_rel=$(jq -s --slurpfile t "$work/table.json" '
    [ .[] | select(.point != null) | . as $c
      | ($t[0].points[$c.point].lap_time_s) as $lap
      | (($lap - $c.cold_lap_time_s) / $c.cold_lap_time_s | fabs) ] | max' "$work/cold.jsonl")
  echo "{\"sweep\":\"$sweep\",\"runs\":$repeat,\"median_wall_s\":$median,\"worst_wall_s\":$worst,\"max_relative_difference_to_cold\":$worst_rel}"
done
