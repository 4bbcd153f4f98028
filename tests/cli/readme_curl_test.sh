#!/usr/bin/env bash
# The README's "curl, copy-paste ready" section, run as written against a fresh server, and each
# answer checked: ids, HTTP codes, the fields its jq filters pick. The section's commands run in
# one shell (set -e, pipefail), in a folder laid out like a checkout (build/bin, ../shared/data),
# with only the `S=` line pointed at the test's server. curl is wrapped to fail on an HTTP error
# (--fail-with-body) and to note each answer's code; the commands' text is not changed.
# Every command of the section must have a check here, so a new README command needs one.
# Usage: readme_curl_test.sh README.md BIN_DIR DATA_DIR
set -euo pipefail
readme=$1 bin_dir=$2 data_dir=$3
server=$bin_dir/pitwall-server
server_flags="--workers 2"
. "$(dirname "$0")/test_server.sh"

# The section's sh blocks: from its heading to the next heading outside a code block.
awk '/^### curl, copy-paste ready/ { f = 1; next }
     f && !inb && /^#/ { exit }
     f && /^```/ { inb = !inb; next }
     f && inb' "$readme" > "$work/section.sh"
[ -s "$work/section.sh" ] || fail "no sh block under '### curl, copy-paste ready' in $readme"
[ "$(grep -cx 'S=http://127.0.0.1:8080' "$work/section.sh")" -eq 1 ] ||
  fail "the section must set the server once, as S=http://127.0.0.1:8080"

# One file per logical command (backslash continuations joined); comments and blank lines dropped.
mkdir -p "$work/cmd" "$work/out" "$work/err" "$work/var"
n=0 cmd=""
while IFS= read -r line || [ -n "$line" ]; do
  if [ -z "$cmd" ] && { [[ $line =~ ^[[:space:]]*# ]] || [[ $line =~ ^[[:space:]]*$ ]]; }; then continue; fi
  cmd+="$line"$'\n'
  [[ $line =~ \\$ ]] && continue
  n=$((n + 1))
  printf '%s' "$cmd" > "$work/cmd/$n"
  cmd=""
done < "$work/section.sh"
[ -z "$cmd" ] || fail "the section ends inside a continued line: $cmd"
commands=$n

# The runner: each command's stdout and stderr to its own file, assignments' values noted.
runner=$work/runner.sh
{
  echo 'set -Eeo pipefail'
  # shellcheck disable=SC2016
  echo 'curl() {
  local a
  for a in "$@"; do case $a in -w|--write-out) command curl --fail-with-body "$@"; return; esac; done
  command curl --fail-with-body -w "%{stderr}HTTP %{http_code}\n" "$@"
}'
  # The trap runs inside the command's redirections: it notes the command in a file of its own.
  printf "trap 'echo \$__n > %q' ERR\n" "$work/failed"
  for i in $(seq "$commands"); do
    text=$(cat "$work/cmd/$i")
    [ "$text" = 'S=http://127.0.0.1:8080' ] && text="S=$url"
    echo "__n=$i"
    printf '{ %s\n} > %q 2> %q\n' "$text" "$work/out/$i" "$work/err/$i"
    if [[ $text =~ ^([A-Z_][A-Z0-9_]*)= ]]; then
      printf 'printf "%%s\\n" "$%s" > %q\n' "${BASH_REMATCH[1]}" "$work/var/${BASH_REMATCH[1]}"
    fi
  done
} > "$runner"

mkdir -p "$work/repo/build" "$work/shared"
ln -s "$(cd "$bin_dir" && pwd)" "$work/repo/build/bin"
ln -s "$(cd "$data_dir" && pwd)" "$work/shared/data"
if ! (cd "$work/repo" && bash "$runner") 2> "$work/runner.err"; then
  failed=$(cat "$work/failed" 2> /dev/null || true)
  [ -n "$failed" ] || fail "the section did not run: $(cat "$work/runner.err")"
  fail "README command $failed failed: $(cat "$work/cmd/$failed")
stdout: $(head -c 2000 "$work/out/$failed")
stderr: $(head -c 2000 "$work/err/$failed")"
fi

# --- checks, each on the one command whose text contains a fixed string
declare -A checked
find_cmd() { # TEXT: sets i to the index of the one command containing TEXT
  local hits
  hits=$(grep -lF -- "$1" "$work"/cmd/* | xargs -r -n1 basename)
  [ "$(echo "$hits" | grep -c .)" -eq 1 ] || fail "the README's curl section should have one command with '$1', has: ${hits:-none}"
  i=$hits
  checked[$i]=1
}
out() { cat "$work/out/$1"; }
code() { sed -n 's/^HTTP \([0-9]*\)$/\1/p' "$work/err/$1" | tail -n 1; }
var() { cat "$work/var/$1"; }
expect_code() { # INDEX CODE...
  local i=$1 got
  got=$(code "$i")
  shift
  for c in "$@"; do [ "$got" = "$c" ] && return 0; done
  fail "$(cat "$work/cmd/$i"): HTTP $got, expected $*"
}
expect_json() { # INDEX JQ-FILTER (on the command's stdout)
  jq -e "$2" "$work/out/$1" > /dev/null 2>&1 || fail "$(cat "$work/cmd/$1")
answered: $(head -c 1500 "$work/out/$1")
expected: $2"
}
server_json() { # PATH JQ-FILTER (on the server's answer now)
  local body
  body=$(command curl -s "$url$1")
  jq -en --argjson b "$body" "\$b | $2" > /dev/null || fail "GET $1: $body
expected: $2"
}

submitted() { # VAR: sets job to the id kept by the README's VAR=$(curl ... $S/v1/jobs | jq .id)
  find_cmd "$1=\$("
  expect_code "$i" 202
  job=$(var "$1")
  [[ $job =~ ^[0-9]+$ ]] || fail "$1 is '$job', not a job id"
}
followed() { # VAR: the job's event stream was read to its end
  find_cmd "\$S/v1/jobs/\$$1/events"
  expect_code "$i" 200
}

find_cmd 'S=http://127.0.0.1:8080'
find_cmd '-F name=FSG $S/v1/tracks'
expect_code "$i" 201
expect_json "$i" '.id == 1 and .name == "FSG" and .facts.length_m > 300'
find_cmd 'name=Spielberg&filename=Spielberg.csv'
expect_code "$i" 201
expect_json "$i" '.id == 2 and .name == "Spielberg" and .facts.length_m > 4000'
find_cmd 'vehicle default > car.json'
jq -e '.mass_kg > 0' "$work/repo/car.json" > /dev/null || fail "car.json is not a vehicle"
find_cmd '@car.json $S/v1/vehicles'
expect_code "$i" 201
expect_json "$i" '.id == 2 and .is_default == false'
find_cmd '"type":"lto","track_id":1,"vehicle_id":2}'
expect_code "$i" 202
expect_json "$i" '.id == 1 and .type == "lto" and .track_id == 1 and .vehicle_id == 2'
find_cmd '$S/v1/jobs/1/events'
expect_code "$i" 200
tail -n 3 "$work/out/$i" | grep -q '^event: succeeded$' || fail "job 1's events do not end with its outcome: $(tail -n 5 "$work/out/$i")"
find_cmd '$S/v1/jobs/1 | jq .'
expect_code "$i" 200
expect_json "$i" '.state == "succeeded" and .result.status == "solved" and .result.lap_time_s > 15 and .result.lap_time_s < 25'
find_cmd 'raceline.csv  "$S/v1/jobs/1/raceline?format=tum"'
expect_code "$i" 200
grep -q '^# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2' "$work/repo/raceline.csv" || fail "raceline.csv is not a TUM race line"
find_cmd 'raceline.json "$S/v1/jobs/1/raceline?format=json"'
expect_code "$i" 200
jq -e '(.points | length) > 100' "$work/repo/raceline.json" > /dev/null || fail "raceline.json has no points"
find_cmd 'If-None-Match'
[ "$(out "$i")" = 304 ] || fail "the If-None-Match request answered $(out "$i"), the README says 304"
find_cmd '$S/v1/tracks/1/deployment'
expect_code "$i" 200 201
expect_json "$i" '.job_id == 1 and .track_id == 1 and .vehicle_id == 2 and .note == "FSG race day"'
find_cmd 'car_raceline.csv "$S/v1/tracks/1/raceline?vehicle_id=2"'
headers=$(tr -d '\r' < "$work/out/$i")
grep -q '^HTTP/1.1 200' <<< "$headers" && grep -qx 'X-Pitwall-Job-Id: 1' <<< "$headers" &&
  grep -qx 'X-Pitwall-Deployed: true' <<< "$headers" && grep -q '^X-Pitwall-Solver-Version: ' <<< "$headers" ||
  fail "the deployed line's headers (job id, solver version, hash): $headers"
grep -qx "X-Content-SHA256: $(sha256sum "$work/repo/car_raceline.csv" | cut -d' ' -f1)" <<< "$headers" ||
  fail "X-Content-SHA256 is not the hash of the bytes served"
find_cmd 'mpc-curv --track'
expect_json "$i" '.ok == true and .mode == "mpc" and (.delta_cmd | type) == "number"'

submitted SIM
sim=$job
server_json "/v1/jobs/$sim" '.type == "sim" and .lto_job_id == 1 and .options.laps == 2 and .state == "succeeded"'
followed SIM
find_cmd 'sim.csv $S/v1/jobs/$SIM/log'
expect_code "$i" 200
head -n 1 "$work/repo/sim.csv" | grep -q '^time_s,s_m,n_m,' || fail "sim.csv is not a sim log: $(head -n 1 "$work/repo/sim.csv")"
[ "$(wc -l < "$work/repo/sim.csv")" -gt 1000 ] || fail "sim.csv has fewer rows than two laps at 25 ms"
find_cmd '$S/v1/jobs/$SIM/analysis'
expect_code "$i" 200
# Two laps, as asked; the sectors name corners and add up to the analysed lap's time (without
# ?lap=, the fastest complete one).
expect_json "$i" '(.laps | length) == 2 and all(.laps[]; .complete and (.lap_time_s | type) == "number"
  and (.gap_to_plan_s | type) == "number" and (.deadline_misses | type) == "number")
  and (.sectors | length) >= 5 and all(.sectors[]; (.name | type) == "string"
  and (.time_s | type) == "number" and (.delta_s | type) == "number")
  and ([.sectors[].name] | index("T1")) != null
  and (([.sectors[].time_s] | add) - ([.laps[] | select(.complete) | .lap_time_s] | min) | fabs) < 0.01'
analysis=$(out "$i")
find_cmd '$S/v1/compare?a=1&b=$SIM'
expect_code "$i" 200
# The comparison takes the same lap as the analysis: the fastest complete one.
expect_json "$i" "(.delta_s - $(jq '[.laps[] | select(.complete)] | min_by(.lap_time_s) | .gap_to_plan_s' <<< "$analysis") | fabs) < 1e-6
  and (.differences | map(.name) | index(\"type\")) != null"

find_cmd 'LOG=$('
expect_code "$i" 201
log_id=$(var LOG)
[[ $log_id =~ ^[0-9]+$ ]] || fail "LOG is '$log_id', not a log id"
submitted IDENT
server_json "/v1/jobs/$job" '.type == "identify" and .log_id == '"$log_id"' and .state == "succeeded"
  and (.identified_vehicle_id | type) == "number"'
followed IDENT
find_cmd '$S/v1/jobs/$IDENT | jq'
expect_code "$i" 200
# The sim drove the file's car: every value within 5% of the file's, inside its interval.
expect_json "$i" '(.parameters | length) == 3 and all(.parameters[]; ((.value / .nominal - 1) | fabs) < 0.05
  and .ci95[0] < .value and .ci95[1] > .value) and (.identified_vehicle_id | type) == "number"'
server_json "/v1/vehicles/$(jq .identified_vehicle_id "$work/out/$i")" \
  '.identified.log_id == '"$log_id"' and .identified.parent_vehicle_id == 2 and .is_default == false'
find_cmd 'identified.csv'
expect_code "$i" 200
grep -q '^# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2' "$work/repo/identified.csv" ||
  fail "identified.csv is not a TUM race line"

submitted EULER
server_json "/v1/jobs/$job" '.type == "lto" and .options.scheme == "euler" and .track_id == 1 and .state == "succeeded"'
followed EULER
find_cmd '$S/v1/compare?a=1&b=$EULER'
expect_code "$i" 200
# Two transcriptions of one lap: a small delta; the three sectors that differ most.
expect_json "$i" '(.delta_s | type) == "number" and (.delta_s | fabs) < 0.5 and (.largest_sectors | length) == 3
  and all(.largest_sectors[]; (.name | type) == "string" and (.delta_s | type) == "number")'

submitted SWEEP
sweep=$job
server_json "/v1/jobs/$sweep" '.type == "sweep" and .state == "succeeded" and .result.solved == 11
  and .result.fastest.values.mass_kg == 150'
followed SWEEP
find_cmd '$S/v1/jobs/$SWEEP/result | jq'
expect_code "$i" 200
# Eleven rows, the masses as asked, every lap time solved; in the car model (the default) a
# heavier car is slower (load transfer, the wheels' inertia and the downforce's share of the grip;
# in the paper's model, whose grip grows with the load alone, it is faster): the lap time rises
# along the sweep.
[ "$(grep -c . "$work/out/$i")" -eq 11 ] || fail "the sweep's table has not 11 rows: $(out "$i")"
jq -se 'map(.mass_kg) == [150,160,170,180,190,200,210,220,230,240,250]
  and all(.[]; (.lap_time_s | type) == "number" and (.s_per_unit.mass_kg | type) == "number")
  and ([.[].lap_time_s] | . == sort)' "$work/out/$i" > /dev/null ||
  fail "the sweep's rows: $(out "$i")"
find_cmd 'sweep.csv "$S/v1/jobs/$SWEEP/result?format=csv"'
expect_code "$i" 200
head -n 1 "$work/repo/sweep.csv" | grep -q '^point,mass_kg,state,lap_time_s,s_per_unit:mass_kg,' &&
  [ "$(grep -c ',solved,' "$work/repo/sweep.csv")" -eq 11 ] || fail "sweep.csv: $(head -c 600 "$work/repo/sweep.csv")"
find_cmd 'point_0.json $S/v1/jobs/$SWEEP/points/0/raceline'
expect_code "$i" 200
jq -e '(.points | length) > 100' "$work/repo/point_0.json" > /dev/null || fail "point_0.json has no points"
submitted FRONTIER
server_json "/v1/jobs/$job" '.type == "frontier" and .state == "succeeded" and .result.solved == 3'
followed FRONTIER
find_cmd '$S/v1/jobs/$FRONTIER/result | jq'
expect_code "$i" 200
# Three budgets as asked; a larger one never slows the lap, none is exceeded; the tightest binds
# (a slower lap, seconds per kWh well below 0), 0.08 kWh is above what the free lap takes.
[ "$(grep -c . "$work/out/$i")" -eq 3 ] || fail "the frontier's table has not 3 rows: $(out "$i")"
jq -se 'map(.budget) == [0.05,0.065,0.08]
  and all(.[]; (.lap_time_s | type) == "number" and .energy_per_lap_kwh <= .budget * 1.000001)
  and .[1].lap_time_s <= .[0].lap_time_s and .[2].lap_time_s <= .[1].lap_time_s
  and .[0].seconds_per_kwh < -10 and (.[2].seconds_per_kwh | fabs) < 1' "$work/out/$i" > /dev/null ||
  fail "the frontier's rows: $(out "$i")"
find_cmd '$S/v1/jobs?state=running&type=lto&limit=10'
expect_code "$i" 200
expect_json "$i" '(.items | type) == "array" and all(.items[]; .state == "running" and .type == "lto")'
submitted LONG
long=$job
find_cmd '$S/v1/jobs/$LONG/cancel'
expect_code "$i" 200 202
expect_json "$i" ".id == $long and .track_id == 2 and (.cancel_requested or .state == \"cancelled\")"
# The comment's other half: a finished job answers 409.
[ "$(command curl -s -o /dev/null -w '%{http_code}' -X POST "$url/v1/jobs/1/cancel")" = 409 ] ||
  fail "cancelling a finished job does not answer 409, as the README says"
find_cmd '$S/v1/lap-times?track_id=1&vehicle_id=2'
expect_code "$i" 200
expect_json "$i" "([.items[] | select(.job_id == 1 and .type == \"lto\")] | length) == 1
  and ([.items[] | select(.job_id == $sim)] | length) == 2"
find_cmd '$S/metrics'
expect_code "$i" 200
grep -q '^pitwall_jobs{state="succeeded"} [1-9]' "$work/out/$i" || fail "metrics: $(head -c 500 "$work/out/$i")"

for i in $(seq "$commands"); do
  [ -n "${checked[$i]:-}" ] || fail "README curl command $i has no check in $0: $(cat "$work/cmd/$i")"
done
echo "the README's curl section: $commands commands ran, each answer as the README says"
