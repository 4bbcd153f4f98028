#!/usr/bin/env bash
# pitwall sweep against a real pitwall-server: a 2 x 2 grip x mass sweep printed as a table and
# written as CSV (the same lap times), and the exit codes of a bad --param (2, usage) and of a
# parameter the server refuses (3, naming the nearest key).
# Usage: sweep_command_test.sh PITWALL PITWALL_SERVER FSG
set -euo pipefail
pitwall=$1 server=$2 fsg=$3
server_flags="--workers 2"
. "$(dirname "$0")/test_server.sh"

out=$("$pitwall" sweep --track "$fsg" --nodes 300 --param tire_front.D=1.3:1.5:2 \
  --param mass_kg=180:200:2 --csv "$work/sweep.csv" 2> "$work/progress.txt") || fail "sweep exit $?: $out"
last=$(tail -n 1 <<< "$out")
jq -e '.type == "sweep" and .state == "succeeded" and .total == 4 and .solved == 4
  and .csv != null and (.fastest.lap_time_s | type) == "number"' <<< "$last" > /dev/null || fail "sweep: $last"
grep -q "^pitwall: sweep job 1 queued" "$work/progress.txt" || fail "no job line: $(head -n 3 "$work/progress.txt")"
grep -q "point 4/4" "$work/progress.txt" || fail "no point progress lines: $(cat "$work/progress.txt")"
# The table: a header and one row per point, axis 0 major; its lap times are the CSV's.
[ "$(sed -n 2,5p <<< "$out" | grep -c ' solved ')" -eq 4 ] || fail "table: $out"
head -n 1 "$work/sweep.csv" | grep -q '^point,tire_front.D,mass_kg,state,lap_time_s,s_per_unit:tire_front.D,s_per_unit:mass_kg,' ||
  fail "csv header: $(head -n 1 "$work/sweep.csv")"
[ "$(wc -l < "$work/sweep.csv")" -eq 5 ] || fail "csv rows: $(cat "$work/sweep.csv")"
for row in 1 2 3 4; do
  csv_lap=$(sed -n "$((row + 1))p" "$work/sweep.csv" | cut -d, -f5)
  table_lap=$(sed -n "$((row + 1))p" <<< "$out" | awk '{print $5}')
  awk -v a="$csv_lap" -v b="$table_lap" 'BEGIN { exit !(a - b < 1e-4 && b - a < 1e-4) }' ||
    fail "row $row: csv $csv_lap, table $table_lap"
done
# More grip is faster at either mass (tire_front.D is the front axle's friction coefficient).
awk -F, 'NR > 1 { lap[$1] = $5 } END { exit !(lap[2] < lap[0] && lap[3] < lap[1]) }' "$work/sweep.csv" ||
  fail "more front grip is not faster: $(cat "$work/sweep.csv")"

set +e
"$pitwall" sweep --track-id 1 --param mass_kg=150:250 > /dev/null 2> "$work/usage.txt"; rc=$?
[ $rc -eq 2 ] && grep -q "KEY=FROM:TO:POINTS" "$work/usage.txt" || fail "a bad --param: exit $rc, $(cat "$work/usage.txt")"
"$pitwall" sweep --track-id 1 --param tire_front.d=1.2:1.8:3 > /dev/null 2> "$work/refused.txt"; rc=$?
[ $rc -eq 3 ] && grep -q "did you mean 'tire_front.D'" "$work/refused.txt" || fail "an unknown key: exit $rc, $(cat "$work/refused.txt")"
set -e
echo "pitwall sweep: table, CSV and exit codes as documented"
