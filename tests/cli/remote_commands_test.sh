#!/usr/bin/env bash
# The CLI against a real pitwall-server: submit --wait, status, fetch (by job and by track),
# jobs, and the exit codes scripts rely on. Usage: remote_commands_test.sh PITWALL PITWALL_SERVER FSG
set -euo pipefail
pitwall=$1 server=$2 fsg=$3
server_flags="--workers 1"
. "$(dirname "$0")/test_server.sh"

out=$("$pitwall" submit --track "$fsg" --nodes 300 --wait 2> "$work/progress.txt") || fail "submit --wait exit $?"
echo "$out" | grep -q '"state":"succeeded"' || fail "submit --wait: $out"
grep -q "Ipopt iteration" "$work/progress.txt" || fail "no plain progress lines when not a TTY"
grep -q "^pitwall: uploaded track 1 for $fsg$" "$work/progress.txt" || fail "a new track must say uploaded: $(head -n 3 "$work/progress.txt")"
job=$(echo "$out" | sed -n 's/.*"id":\([0-9]*\).*/\1/p')

"$pitwall" status "$job" | grep -q '"progress":1' || fail "status"
# wait on a job that has ended: its outcome only, no replay of its events.
"$pitwall" wait "$job" > "$work/wait.json" 2> "$work/wait.txt" || fail "wait on a finished job exit $?"
grep -q '"state":"succeeded"' "$work/wait.json" || fail "wait on a finished job: $(cat "$work/wait.json")"
if grep -q "Ipopt iteration" "$work/wait.txt"; then fail "wait replays a finished job's events: $(cat "$work/wait.txt")"; fi
# Every job option of the server's table is a flag of submit, and reaches the job typed.
help=$("$pitwall" submit --help)
for flag in $(curl -s "$url/v1/job-options" | jq -r '.fields[][] | .cli_flag'); do
  grep -q -- "$flag" <<< "$help" || fail "submit --help lacks $flag"
done
queued=$("$pitwall" submit --track-id 1 --scheme euler --no-refine --vx-max-mps 17 --max-cpu-time-s 30 2>/dev/null |
  sed -n 's/.*"id":\([0-9]*\).*/\1/p')
curl -s -X POST "$url/v1/jobs/$queued/cancel" > /dev/null
curl -s "$url/v1/jobs/$queued" | jq -e '.options.scheme == "euler" and .options.refine == false and
  .options.vx_max_mps == 17 and .options.max_cpu_time_s == 30' > /dev/null || fail "submit flags: $(curl -s "$url/v1/jobs/$queued")"
fetched=$("$pitwall" fetch "$job" --out "$work/line.csv") || fail "fetch exit $?"
sha=$(sha256sum "$work/line.csv" | cut -d' ' -f1)
echo "$fetched" | grep -q "\"sha256\":\"$sha\"" || fail "fetched bytes do not match the server's hash: $fetched"
grep -q "^# s_m; x_m; y_m" "$work/line.csv" && grep -q "^# model: car$" "$work/line.csv" || fail "not a TUM race line with its model (car, the default)"
# --version is the solver version the server stamps on the race line it serves.
echo "$fetched" | grep -q "\"solver_version\":\"$("$pitwall" --version)\"" || fail "pitwall --version $("$pitwall" --version) is not the race line's: $fetched"
by_track=$("$pitwall" fetch --track-id 1 --vehicle-id 1 --format json --out "$work/line.json" 2>/dev/null || true)
echo "$by_track" | grep -q '"job_id":'"$job"'[,}]' || fail "fetch by track: $by_track"
# Deployment: pin the job, the car's fetch says so, and the car binary drives the fetched file.
set +e
car_fetch=$("$pitwall" fetch --track-id 1 --out "$work/car.csv" 2> "$work/car_fetch.txt"); rc=$?
set -e
[ $rc -eq 7 ] || fail "a fetch with nothing deployed must exit 7, not $rc"
grep -q "warning: nothing is deployed for track 1" "$work/car_fetch.txt" || fail "no warning: $(cat "$work/car_fetch.txt")"
echo "$car_fetch" | jq -e '.deployed == false and (.job_id | type) == "number"' > /dev/null || fail "nothing pinned yet: $car_fetch"
mpc=$(dirname "$pitwall")/mpc-curv
echo '{"t": 0.0, "x": 5.99, "y": 0.59, "psi": -1.47, "vx": 20.0, "vy": 0.0, "r": 0.0, "delta": 0.0, "T": 0.2}' |
  "$mpc" --track "$fsg" --raceline "$work/car.csv" > "$work/cmd.ndjson" 2> "$work/mpc.err" || fail "mpc-curv on the fetched race line: $(cat "$work/mpc.err")"
grep -q '"delta_cmd"' "$work/cmd.ndjson" || fail "mpc-curv answered nothing: $(cat "$work/mpc.err")"
"$pitwall" jobs --state succeeded 2>/dev/null | grep -q "\"id\":$job" || fail "jobs"
# compare: a second line of the same track (the same file again: the server's stored track) on a
# coarser grid; lap times as the jobs say, the delta their difference, the corner sectors in a
# table on stdout, the JSON its last line.
out2=$("$pitwall" submit --track "$fsg" --nodes 200 --wait 2> "$work/second.txt") || fail "second submit exit $?"
grep -q "^pitwall: found stored track 1 for $fsg$" "$work/second.txt" || fail "the same file again must find track 1: $(head -n 3 "$work/second.txt")"
job2=$(echo "$out2" | sed -n 's/.*"id":\([0-9]*\).*/\1/p')
cmp=$("$pitwall" compare "$job" "$job2" 2>/dev/null) || fail "compare exit $?"
# jq, not python3: a pristine Debian 12 has no python3 until the browser test's npm pulls it in.
last_line() { printf '%s\n' "$1" | tail -n 1; }
jq -en --argjson c "$(last_line "$cmp")" --argjson a "$(last_line "$out")" \
      --argjson b "$(last_line "$out2")" '
  (($c.a.lap_time_s - $a.lap_time_s) | fabs) < 1e-9 and
  (($c.b.lap_time_s - $b.lap_time_s) | fabs) < 1e-9 and
  (($c.delta_s - ($b.lap_time_s - $a.lap_time_s)) | fabs) < 1e-9 and
  ($c.largest_sectors | length) == 3 and $c.sector_source == "corners" and
  ([$c.sectors[] | select(.kind == "corner")] | length) >= 5 and
  ($c.differences | map(.name) | index("options.nodes")) != null' > /dev/null || fail "compare: $cmp"
echo "$cmp" | grep -q "delta B - A" || fail "compare prints no summary: $cmp"
echo "$cmp" | grep -q "differs: options.nodes 300 -> 200" || fail "compare does not name the option: $cmp"
sectors=$(jq -n --argjson c "$(last_line "$cmp")" '$c.sectors | length')
[ "$(echo "$cmp" | grep -cE '^  sector +[0-9]')" -eq "$sectors" ] || fail "compare does not list its $sectors sectors: $cmp"
"$pitwall" compare "$job" "$job2" --sectors 4 2>/dev/null | tail -n 1 | jq -e '.sectors | length == 4' > /dev/null || fail "compare --sectors 4"

set +e
"$pitwall" submit --track-id 1 --horizon 10 > /dev/null 2> "$work/usage.txt"; [ $? -eq 2 ] || fail "a sim option on an LTO job must exit 2"
grep -q -- "--horizon is an option of sim jobs" "$work/usage.txt" || fail "the usage error must name the flag: $(cat "$work/usage.txt")"
"$pitwall" submit --track-id 1 --nodes many > /dev/null 2> "$work/usage.txt"; [ $? -eq 2 ] || fail "a non-integer --nodes must exit 2"
grep -q -- "--nodes must be an integer" "$work/usage.txt" || fail "$(cat "$work/usage.txt")"
"$pitwall" status 999 > /dev/null 2>&1; [ $? -eq 3 ] || fail "unknown job must exit 3"
"$pitwall" submit --track-id 1 --nodes -3 > "$work/bad.json" 2>&1; [ $? -eq 3 ] || fail "bad option must exit 3"
grep -q "options.nodes" "$work/bad.json" || fail "the server's problem must name the field"
PITWALL_SERVER=http://127.0.0.1:1 "$pitwall" jobs > /dev/null 2>&1; [ $? -eq 5 ] || fail "unreachable must exit 5"
long=$("$pitwall" submit --track-id 1 --nodes 6000 2>/dev/null | sed -n 's/.*"id":\([0-9]*\).*/\1/p')
"$pitwall" wait "$long" --timeout 1 --quiet > /dev/null 2>&1; [ $? -eq 6 ] || fail "wait --timeout must exit 6"
"$pitwall" fetch "$long" --out "$work/none.csv" > /dev/null 2>&1; [ $? -eq 3 ] || fail "fetch of an unfinished job must exit 3"
[ ! -e "$work/none.csv" ] || fail "a failed fetch must not leave a file"
"$pitwall" wait > /dev/null 2>&1; [ $? -eq 2 ] || fail "usage must exit 2"
"$pitwall" compare "$job" "$long" > "$work/cmp_bad.json" 2>&1; [ $? -eq 3 ] || fail "compare with an unfinished job must exit 3"
grep -q '"parameter":"b"' "$work/cmp_bad.json" || fail "compare must say which job: $(cat "$work/cmp_bad.json")"
"$pitwall" compare "$job" > /dev/null 2>&1; [ $? -eq 2 ] || fail "compare with one id must exit 2"
set -e
echo "remote commands: ok"
