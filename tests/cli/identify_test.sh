#!/usr/bin/env bash
# pitwall identify on a lap the `full` plant drove with 10% less grip than the controller's
# vehicle file says: the identified grip is the plant's (within 3%), the mass the file's (within
# 5%), the written vehicle file is valid, and the race line solved for it is slower than the
# nominal one; sim --adapt drives a lap (from rest), identifies and drives on, and drives another
# lap on the given line when the first did not determine the car. Bad logs are exit 3 naming
# what is wrong; --out without --track and --adapt with one lap are exit 2.
# Usage: identify_test.sh PITWALL FSG
set -euo pipefail
pitwall=$1 fsg=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$pitwall" vehicle default > "$work/car.json"
jq '.tire_front.D *= 0.9 | .tire_rear.D *= 0.9' "$work/car.json" > "$work/less_grip.json"
nominal=$("$pitwall" lto --track "$fsg" --out "$work/line.csv" | tail -n 1) || fail "LTO"
"$pitwall" sim --track "$fsg" --raceline "$work/line.csv" --plant-vehicle "$work/less_grip.json" \
  --laps 1 --out "$work/log.csv" --quiet > /dev/null || fail "the lap on the less-grip plant"

out=$("$pitwall" identify --log "$work/log.csv" --track "$fsg" --out "$work/new_line.csv" \
  --out-vehicle "$work/identified.json" 2> "$work/identify.err" | tail -n 1) || fail "identify exit $?: $(cat "$work/identify.err")"
front=$(jq -r '.tire_front.D' "$work/less_grip.json")
jq -en --argjson o "$out" --argjson d "$front" '
  ($o.identification.parameters | map({(.key): .}) | add) as $p
  | $o.status == "identified" and $o.model == "car"
  | . and (($p["tire_front.D"].value / $d - 1) | fabs) < 0.03
  | . and (($p["tire_rear.D"].value / $d - 1) | fabs) < 0.03
  | . and (($p["mass_kg"].value / 190 - 1) | fabs) < 0.05
  | . and ($p["mass_kg"].ci95[0] < $p["mass_kg"].value and $p["mass_kg"].ci95[1] > $p["mass_kg"].value)
  | . and $o.identification.samples > 600' > /dev/null || fail "identified values: $out"
grep -q '^  tire_front.D ' "$work/identify.err" || fail "no table on stderr: $(cat "$work/identify.err")"
"$pitwall" vehicle check "$work/identified.json" > /dev/null || fail "the identified vehicle file is not valid"
jq -en --argjson v "$(cat "$work/identified.json")" --argjson o "$out" \
  '$v.tire_front.D == ($o.identification.parameters[] | select(.key == "tire_front.D") | .value)' \
  > /dev/null || fail "the vehicle file does not hold the identified grip"
jq -en --argjson o "$out" --argjson n "$nominal" \
  '$o.lto.status == "solved" and $o.lto.lap_time_s > 1.02 * $n.lap_time_s' > /dev/null \
  || fail "the identified car's line must be slower than the nominal one: $(jq -c .lto <<< "$out") vs $(jq -c .lap_time_s <<< "$nominal")"
[ -s "$work/new_line.csv" ] || fail "no race line written"

# sim --adapt: lap 1 on the nominal line, the car identified from it, laps 2.. on its line.
adapt=$("$pitwall" sim --track "$fsg" --raceline "$work/line.csv" --plant-vehicle "$work/less_grip.json" \
  --laps 2 --adapt --quiet | tail -n 1) || fail "sim --adapt exit $?: $adapt"
jq -en --argjson a "$adapt" '$a.status == "completed" and ($a.lap_times_s | length) == 2
  and ($a.adapt.identification.parameters | map(.key)) == ["tire_front.D", "tire_rear.D", "mass_kg"]
  and $a.adapt.lto.status == "solved" and $a.adapt.replan_wall_s > 0
  and $a.adapt.learning_laps == 1 and ($a.message | test("lap 1 on the given line, lap 2 on the identified"))' \
  > /dev/null || fail "sim --adapt summary: $adapt"
# Lap 1 starts from rest unless told otherwise, and a flying one is warned of.
"$pitwall" sim --track "$fsg" --raceline "$work/line.csv" --laps 2 --adapt --start flying --quiet \
  > /dev/null 2> "$work/adapt_flying.err" || fail "sim --adapt --start flying: $(cat "$work/adapt_flying.err")"
grep -q "warning: --adapt with --start flying" "$work/adapt_flying.err" \
  || fail "no warning for a flying identification lap: $(cat "$work/adapt_flying.err")"
# On small_track the paper's model's slow lap from rest (at 0.9 of the believed grip) with 10%
# less grip does not determine the front grip: lap 2 is driven on the given line too, and the car
# is identified from both. (The car model's first lap, faster through the corners, determines it.)
small=$(dirname "$fsg")/../eufs_sim_qut/small_track.csv
"$pitwall" lto --track "$small" --model paper --out "$work/small.csv" > /dev/null || fail "LTO on small_track"
adapt=$("$pitwall" sim --track "$small" --raceline "$work/small.csv" --plant-vehicle "$work/less_grip.json" \
  --model paper --laps 3 --adapt --quiet | tail -n 1) || fail "sim --adapt on small_track exit $?: $adapt"
jq -en --argjson a "$adapt" '$a.status == "completed" and ($a.lap_times_s | length) == 3
  and $a.adapt.learning_laps == 2 and $a.adapt.identification != null
  and ($a.message | test("laps 1-2 on the given line, lap 3 on the identified"))' > /dev/null \
  || fail "sim --adapt on small_track: $adapt"
# With two laps both are on the given line: the car is identified after lap 2 and its line solved.
adapt=$("$pitwall" sim --track "$small" --raceline "$work/small.csv" --plant-vehicle "$work/less_grip.json" \
  --model paper --laps 2 --adapt --quiet | tail -n 1) || fail "sim --adapt --laps 2 on small_track exit $?: $adapt"
jq -en --argjson a "$adapt" '$a.status == "completed" and $a.adapt.learning_laps == 2
  and $a.adapt.lto.status == "solved" and ($a.message | test("no lap left for its line"))' \
  > /dev/null || fail "sim --adapt --laps 2 on small_track: $adapt"

set +e
"$pitwall" sim --track "$fsg" --raceline "$work/line.csv" --laps 1 --adapt > /dev/null 2> "$work/adapt1.err"; rc=$?
[ $rc -eq 2 ] || fail "--adapt with one lap must exit 2, not $rc"
grep -q -- "--adapt needs --laps 2" "$work/adapt1.err" || fail "--adapt --laps 1: $(cat "$work/adapt1.err")"
head -n 20 "$work/log.csv" > "$work/short.csv"
"$pitwall" identify --log "$work/short.csv" > "$work/short.json" 2> "$work/short.err"; rc=$?
[ $rc -eq 3 ] || fail "a 19-row log must exit 3, not $rc"
grep -q "usable rows" "$work/short.err" || fail "short log: $(cat "$work/short.err")"
jq -e '.status == "bad_input" and .input == "log"' "$work/short.json" > /dev/null || fail "short log JSON: $(cat "$work/short.json")"
cut -d, -f1-3 "$work/log.csv" > "$work/columns.csv"
"$pitwall" identify --log "$work/columns.csv" > /dev/null 2> "$work/columns.err"; rc=$?
[ $rc -eq 3 ] || fail "a log without vx_mps must exit 3, not $rc"
grep -q "vx_mps" "$work/columns.err" || fail "missing column: $(cat "$work/columns.err")"
"$pitwall" identify --log "$work/nowhere.csv" > /dev/null 2> "$work/nowhere.err"; rc=$?
[ $rc -eq 3 ] || fail "a missing log must exit 3, not $rc"
"$pitwall" identify --log "$work/log.csv" --out "$work/x.csv" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "--out without --track must exit 2, not $rc"
echo "identify: $(jq -c '[.identification.parameters[] | {key, value}]' <<< "$out")"
