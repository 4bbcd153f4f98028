#!/usr/bin/env bash
# pitwall identify-job against a real pitwall-server, on a lap the `full` plant drove with 10% less
# grip than the vehicle file says: the log uploaded and the job queued (without --wait: queued);
# with --log-id and --wait followed to its end, the identified grip within 3% of the plant's, the
# vehicle file and race line written byte for byte as the API serves the identified vehicle and
# the job's race line, with the job result's values and lap time. A broken log is the server's
# 400 (exit 3, its detail naming the fault), a log off the track its 422; --out without --wait,
# neither --log nor --log-id, are exit 2.
# Usage: identify_job_test.sh PITWALL PITWALL_SERVER FSG
set -euo pipefail
pitwall=$1 server=$2 fsg=$3
server_flags="--workers 2"
. "$(dirname "$0")/test_server.sh"

"$pitwall" vehicle default > "$work/car.json"
jq '.tire_front.D *= 0.9 | .tire_rear.D *= 0.9' "$work/car.json" > "$work/less_grip.json"
"$pitwall" lto --track "$fsg" --out "$work/line.csv" > /dev/null || fail "LTO"
"$pitwall" sim --track "$fsg" --raceline "$work/line.csv" --plant-vehicle "$work/less_grip.json" \
  --laps 1 --out "$work/log.csv" --quiet > /dev/null || fail "the lap on the less-grip plant"

# Without --wait: the log and the track uploaded, the job queued, its id and the log's printed.
queued=$("$pitwall" identify-job --log "$work/log.csv" --track "$fsg" 2> "$work/queued.err" | tail -n 1) ||
  fail "identify-job exit $?: $(cat "$work/queued.err")"
jq -e '.type == "identify" and (.state == "queued" or .state == "running") and .log_id == 1
  and .track_id == 1' <<< "$queued" > /dev/null || fail "queued job: $queued"
grep -q "^pitwall: uploaded log 1 for $work/log.csv (" "$work/queued.err" || fail "no upload line: $(cat "$work/queued.err")"
grep -q "^pitwall: identify job 1 queued" "$work/queued.err" || fail "no job line: $(cat "$work/queued.err")"

# The stored log again, followed to its end, the identified car and its line fetched.
out=$("$pitwall" identify-job --log-id 1 --track-id 1 --wait --quiet --timeout 240 \
  --out-vehicle "$work/identified.json" --out "$work/identified.tum" 2> "$work/wait.err" | tail -n 1) ||
  fail "identify-job --wait exit $?: $(cat "$work/wait.err")"
jq -e '.type == "identify" and .state == "succeeded" and .log_id == 1 and .id == 2
  and (.identified_vehicle_id | type) == "number" and .out_vehicle != null and .out != null' \
  <<< "$out" > /dev/null || fail "finished job: $out"
grep -q '^  tire_front.D ' "$work/wait.err" || fail "no table on stderr: $(cat "$work/wait.err")"
job=$(curl -sf "$url/v1/jobs/2") || fail "GET /v1/jobs/2"
vid=$(jq -r '.identified_vehicle_id' <<< "$job")

# Against what the plant really had: the identified grip within 3% of 0.9 times the file's.
front=$(jq -r '.tire_front.D' "$work/less_grip.json")
jq -en --argjson j "$job" --argjson d "$front" '
  ($j.result.identification.parameters | map({(.key): .}) | add) as $p
  | (($p["tire_front.D"].value / $d - 1) | fabs) < 0.03
    and (($p["tire_rear.D"].value / $d - 1) | fabs) < 0.03
    and $p["mass_kg"].ci95[0] < $p["mass_kg"].value and $p["mass_kg"].ci95[1] > $p["mass_kg"].value' \
  > /dev/null || fail "identified values against the plant: $(jq -c .result.identification.parameters <<< "$job")"
# The printed identification is the job's.
jq -en --argjson j "$job" --argjson o "$out" '$o.identification == $j.result.identification' > /dev/null ||
  fail "the printed identification is not the job's"
# The vehicle file: the stored identified vehicle's document, holding the job's values.
curl -sf "$url/v1/vehicles/$vid" | jq '.params' > "$work/api_vehicle.json" || fail "GET /v1/vehicles/$vid"
jq -en --slurpfile a "$work/api_vehicle.json" --slurpfile f "$work/identified.json" '$a[0] == $f[0]' > /dev/null ||
  fail "the vehicle file is not vehicle $vid's document"
jq -en --slurpfile f "$work/identified.json" --argjson j "$job" '
  ($j.result.identification.parameters | map({(.key): .value}) | add) as $p
  | $f[0].tire_front.D == $p["tire_front.D"] and $f[0].tire_rear.D == $p["tire_rear.D"]
    and $f[0].mass_kg == $p["mass_kg"]' > /dev/null ||
  fail "the vehicle file does not hold the job's identified values"
"$pitwall" vehicle check "$work/identified.json" > /dev/null || fail "the identified vehicle file is not valid"
# The race line: the job's, byte for byte, with the job's lap time; a car reads it.
curl -sf "$url/v1/jobs/2/raceline?format=tum" > "$work/api_line.tum" || fail "GET raceline"
cmp -s "$work/api_line.tum" "$work/identified.tum" || fail "the race line file is not the job's"
lap=$(jq -r '.result.lap_time_s' <<< "$job")
[ "$(grep -vc '^#' "$work/identified.tum")" -gt 100 ] || fail "the race line has no rows"
awk -v a="$lap" -v b="$(jq -r .lap_time_s <<< "$out")" 'BEGIN { exit !(a == b && a > 0) }' ||
  fail "lap time: job $lap, printed $(jq -r .lap_time_s <<< "$out")"

set +e
# A broken log: the server's 400, its detail naming the missing column; nothing queued.
cut -d, -f1-3 "$work/log.csv" > "$work/columns.csv"
"$pitwall" identify-job --log "$work/columns.csv" --track-id 1 --wait > "$work/broken.json" 2> "$work/broken.err"; rc=$?
[ $rc -eq 3 ] || fail "a log without vx_mps must exit 3, not $rc: $(cat "$work/broken.err")"
grep -q "HTTP 400: log: line [0-9]*: the header has no column vx_mps" "$work/broken.err" ||
  fail "broken log: $(cat "$work/broken.err")"
jq -e '.status == "error" and .problem.type == "/problems/unreadable_log" and (.problem.line | type) == "number"' \
  "$work/broken.json" > /dev/null || fail "broken log JSON: $(cat "$work/broken.json")"
[ "$(curl -sf "$url/v1/jobs" | jq '.items | length')" -eq 2 ] || fail "a job was queued for the broken log"
# A log of another track: refused before it is queued, naming the log.
awk -F, 'BEGIN { OFS = "," } NR == 1 { for (i = 1; i <= NF; i++) if ($i == "s_m") c = i; print; next }
  { $c = $c + 1000; print }' "$work/log.csv" > "$work/far.csv"
"$pitwall" identify-job --log "$work/far.csv" --track-id 1 > "$work/far.json" 2> "$work/far.err"; rc=$?
[ $rc -eq 3 ] && grep -q "HTTP 422" "$work/far.err" && jq -e '.problem.field == "log_id"' "$work/far.json" > /dev/null ||
  fail "a log off the track: exit $rc, $(cat "$work/far.err")"
"$pitwall" identify-job --log-id 1 --track-id 1 --out "$work/x.tum" > /dev/null 2> "$work/nowait.err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--out and --out-vehicle need --wait" "$work/nowait.err" || fail "--out without --wait: exit $rc"
"$pitwall" identify-job --track-id 1 > /dev/null 2> "$work/nolog.err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--log FILE or --log-id N" "$work/nolog.err" || fail "no log: exit $rc"
set -e
echo "identify-job: $(jq -c '[.identification.parameters[] | {key, value}]' <<< "$out")"
