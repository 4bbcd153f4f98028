#!/usr/bin/env bash
# pitwall frontier against a real pitwall-server: a 3-budget frontier on FSG printed as a table
# and written as CSV (the same lap times, the energy used and seconds per kWh), and the exit codes
# of ranges the CLI refuses itself (2, usage: falling, not a number) and of ones the server
# refuses (3: below the least a lap can take, too many points), each naming what is wrong.
# Usage: frontier_command_test.sh PITWALL PITWALL_SERVER FSG
set -euo pipefail
pitwall=$1 server=$2 fsg=$3
server_flags="--workers 2"
. "$(dirname "$0")/test_server.sh"

out=$("$pitwall" frontier --track "$fsg" --nodes 300 --energy 0.05:0.08:3 --csv "$work/frontier.csv" \
  2> "$work/progress.txt") || fail "frontier exit $?: $out"
last=$(tail -n 1 <<< "$out")
jq -e '.type == "frontier" and .state == "succeeded" and .total == 3 and .solved == 3
  and .csv != null' <<< "$last" > /dev/null || fail "frontier: $last"
grep -q "^pitwall: frontier job 1 queued" "$work/progress.txt" || fail "no job line: $(head -n 3 "$work/progress.txt")"
head -n 1 <<< "$out" | grep -q 'used kWh.*s per kWh' || fail "table header: $(head -n 1 <<< "$out")"
head -n 1 "$work/frontier.csv" |
  grep -q '^point,energy_per_lap_kwh,state,lap_time_s,s_per_unit:energy_per_lap_kwh,used:energy_per_lap_kwh,seconds_per_kwh,' ||
  fail "csv header: $(head -n 1 "$work/frontier.csv")"
[ "$(wc -l < "$work/frontier.csv")" -eq 4 ] || fail "csv rows: $(cat "$work/frontier.csv")"
for row in 1 2 3; do
  csv_lap=$(sed -n "$((row + 1))p" "$work/frontier.csv" | cut -d, -f4)
  table_lap=$(sed -n "$((row + 1))p" <<< "$out" | awk '{print $4}')
  awk -v a="$csv_lap" -v b="$table_lap" 'BEGIN { exit !(a - b < 1e-4 && b - a < 1e-4) }' ||
    fail "row $row: csv $csv_lap, table $table_lap"
done
# A larger budget is never slower; no lap uses more than its budget.
awk -F, 'NR > 1 { lap[$1] = $4; if ($6 > $2 * 1.000001) bad = 1 }
  END { exit !(!bad && lap[1] <= lap[0] && lap[2] <= lap[1]) }' "$work/frontier.csv" ||
  fail "not a frontier: $(cat "$work/frontier.csv")"

set +e
"$pitwall" frontier --track-id 1 --energy 0.06:0.05:3 > /dev/null 2> "$work/falling.txt"; rc=$?
[ $rc -eq 2 ] && grep -q "must rise" "$work/falling.txt" || fail "falling budgets: exit $rc, $(cat "$work/falling.txt")"
"$pitwall" frontier --track-id 1 --energy nan:0.05:3 > /dev/null 2> "$work/nan.txt"; rc=$?
[ $rc -eq 2 ] && grep -q "not a finite number" "$work/nan.txt" || fail "nan: exit $rc, $(cat "$work/nan.txt")"
"$pitwall" frontier --track-id 1 > /dev/null 2> "$work/none.txt"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--energy FROM:TO:POINTS" "$work/none.txt" || fail "no --energy: exit $rc, $(cat "$work/none.txt")"
"$pitwall" frontier --track-id 1 --energy 0.01:0.05:3 > /dev/null 2> "$work/least.txt"; rc=$?
[ $rc -eq 3 ] && grep -q "options.energy.from: the budget of 0.01 kWh per lap is below" "$work/least.txt" ||
  fail "below the least: exit $rc, $(cat "$work/least.txt")"
"$pitwall" frontier --track-id 1 --energy 0.04:0.07:60 > /dev/null 2> "$work/many.txt"; rc=$?
[ $rc -eq 3 ] && grep -q "options.energy.points" "$work/many.txt" || fail "too many points: exit $rc, $(cat "$work/many.txt")"
set -e
echo "pitwall frontier: table, CSV and exit codes as documented"
