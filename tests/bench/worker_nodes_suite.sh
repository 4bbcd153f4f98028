#!/usr/bin/env bash
# The regression suite through one API node with 1, then 2 worker nodes (1 job at a time each)
# on a throwaway PostgreSQL 15, each run on a fresh database: wall time of `pitwall regress`
# and the load average before and after (the machine may be shared: a loaded machine's figures
# mean little without it). One tab-separated row per run on stdout; the nodes' logs stay in
# WORK_DIR.
#   tests/bench/worker_nodes_suite.sh [BUILD_DIR] [WORK_DIR]
# SUITE=FILE (default tests/regress/shared_tracks.json); SUITE_CASES=N runs only its first N
# cases (the FS-sized tracks come first); WORKER_NODES="1 2" the runs; PITWALL_PG_BIN where
# initdb and pg_ctl are (default Debian's 15). As root, PostgreSQL runs as `nobody`.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(realpath "${1:-build}")
work=$(realpath -m "${2:-$(mktemp -d)}")
suite=$(realpath "${SUITE:-tests/regress/shared_tracks.json}")
pg_bin=${PITWALL_PG_BIN:-/usr/lib/postgresql/15/bin}
mkdir -p "$work"
chmod 755 "$work"  # PostgreSQL, as nobody, must reach its folder inside
server="$build/bin/pitwall-server"
client="$build/bin/pitwall"

as_pg() { if [ "$(id -u)" = 0 ]; then runuser -u nobody -- "$@"; else "$@"; fi; }
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  [ -d "$work/pg/data" ] && as_pg "$pg_bin/pg_ctl" -D "$work/pg/data" -m fast -w stop >/dev/null 2>&1
  true
}
trap cleanup EXIT

# The subset: the first N cases, with data_dir made absolute so the copy can live in WORK_DIR.
run_suite="$work/suite.json"
python3 - "$suite" "$run_suite" "${SUITE_CASES:-0}" <<'PY'
import json, os, sys
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
suite = json.load(open(src))
suite["data_dir"] = os.path.normpath(os.path.join(os.path.dirname(src), suite["data_dir"]))
if n > 0:
    suite["cases"] = suite["cases"][:n]
json.dump(suite, open(dst, "w"), indent=1)
PY
cases=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['cases']))" "$run_suite")

mkdir -p "$work/pg"
[ "$(id -u)" = 0 ] && chown nobody "$work/pg"
as_pg "$pg_bin/initdb" -D "$work/pg/data" -U pitwall -A trust -E UTF8 --locale=C --no-sync \
  >"$work/pg/initdb.log"
as_pg "$pg_bin/pg_ctl" -D "$work/pg/data" -l "$work/pg/server.log" -w -t 60 \
  -o "-k $work/pg -p 5432 -c listen_addresses=''" start >/dev/null

# Waits for the line a node prints once it serves (API) or claims (worker).
wait_line() {
  local file=$1 pattern=$2
  for _ in $(seq 600); do
    grep -q "$pattern" "$file" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "no '$pattern' in $file" >&2
  return 1
}

printf 'worker_nodes\tcases\twall_s\texit\tload_before\tload_after\n'
for nodes in ${WORKER_NODES:-1 2}; do
  db="suite_nodes_$nodes"
  as_pg "$pg_bin/createdb" -h "$work/pg" -p 5432 -U pitwall "$db"
  url="postgresql://pitwall@/$db?host=$work/pg&port=5432"
  run="$work/nodes-$nodes"
  mkdir -p "$run"
  "$server" --db "$url" --role api --node-name api-1 --port 0 --data-dir "$run" \
    >"$run/api.out" 2>"$run/api.err" &
  pids+=($!)
  wait_line "$run/api.out" "listening on"
  port=$(sed -n 's/.*listening on http:\/\/[^:]*:\([0-9]*\).*/\1/p' "$run/api.out")
  for i in $(seq "$nodes"); do
    "$server" --db "$url" --role worker --node-name "worker-$i" --workers 1 --data-dir "$run" \
      >"$run/worker-$i.out" 2>"$run/worker-$i.err" &
    pids+=($!)
    wait_line "$run/worker-$i.out" "running jobs"
  done
  load_before=$(cut -d' ' -f1-3 /proc/loadavg)
  start=$(date +%s.%N)
  status=0
  "$client" regress --suite "$run_suite" --server "http://127.0.0.1:$port" --against-db \
    --junit "$run/junit.xml" --html "$run/report.html" >"$run/regress.out" 2>"$run/regress.err" || status=$?
  end=$(date +%s.%N)
  load_after=$(cut -d' ' -f1-3 /proc/loadavg)
  printf '%s\t%s\t%.1f\t%s\t%s\t%s\n' "$nodes" "$cases" "$(echo "$end - $start" | bc)" \
    "$status" "$load_before" "$load_after"
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  pids=()
done
