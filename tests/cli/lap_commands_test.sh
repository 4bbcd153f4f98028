#!/usr/bin/env bash
# pitwall log and pitwall analysis against a real pitwall-server: the log's bytes are the
# server's, the analysis tables say what its JSON says, and the refusals (an LTO job's log, an
# unknown job, a lap that was not driven) are clear and exit 3.
# Usage: lap_commands_test.sh PITWALL PITWALL_SERVER FSG
set -euo pipefail
pitwall=$1 server=$2 fsg=$3
server_flags="--workers 1"
. "$(dirname "$0")/test_server.sh"
last_line() { printf '%s\n' "$1" | tail -n 1; }

lto=$("$pitwall" submit --track "$fsg" --wait --quiet 2>/dev/null | tail -n 1 | jq -e .id) || fail "LTO submit"
sim_out=$("$pitwall" submit --lto-job "$lto" --laps 1 --wait --quiet 2>/dev/null) || fail "sim submit exit $?"
sim=$(last_line "$sim_out" | jq -e .id) || fail "sim submit: $sim_out"

# log: to a file and on stdout, byte for byte what the server serves.
curl -sf -o "$work/server_log.csv" "$url/v1/jobs/$sim/log" || fail "GET the log"
saved=$("$pitwall" log "$sim" --out "$work/log.csv") || fail "log --out exit $?"
cmp -s "$work/log.csv" "$work/server_log.csv" || fail "log --out differs from the server's log"
rows=$(($(wc -l < "$work/server_log.csv") - 1))
[ "$rows" -gt 600 ] || fail "a lap of FSG at 25 ms has more than $rows rows"
jq -en --argjson l "$saved" --argjson rows "$rows" --argjson sim "$sim" \
  '$l.status == "ok" and $l.job_id == $sim and $l.rows == $rows' > /dev/null || fail "log --out line: $saved"
"$pitwall" log "$sim" > "$work/stdout.csv" || fail "log to stdout exit $?"
cmp -s "$work/stdout.csv" "$work/server_log.csv" || fail "log on stdout differs from the server's log"

set +e
"$pitwall" log "$lto" --out "$work/lto.csv" > "$work/lto.json" 2> "$work/lto.err"; rc=$?
[ $rc -eq 3 ] || fail "the log of an LTO job must exit 3, not $rc"
grep -q "job $lto is an LTO job; logs are for sim jobs" "$work/lto.err" || fail "LTO job's log: $(cat "$work/lto.err")"
[ ! -e "$work/lto.csv" ] || fail "a refused log must not leave a file"
"$pitwall" log 999 > /dev/null 2> "$work/unknown.err"; rc=$?
[ $rc -eq 3 ] && grep -q "no job with id 999" "$work/unknown.err" || fail "unknown job: exit $rc, $(cat "$work/unknown.err")"
"$pitwall" log > /dev/null 2>&1; [ $? -eq 2 ] || fail "log without a job must exit 2"
"$pitwall" log x1 > /dev/null 2>&1; [ $? -eq 2 ] || fail "log with a bad job id must exit 2"
set -e

# analysis: the tables on stdout agree with the JSON of its last line and with the sim job's own
# result (its lap time, the plan's lap time).
out=$("$pitwall" analysis "$sim") || fail "analysis exit $?"
a=$(last_line "$out")
job=$(curl -sf "$url/v1/jobs/$sim")
plan=$(curl -sf "$url/v1/jobs/$lto")
jq -en --argjson a "$a" --argjson j "$job" --argjson p "$plan" '
  $a.status == "ok" and $a.kind == "sim" and $a.plan_job_id == $p.id and ($a.laps | length) == 1 and
  (($a.laps[0].lap_time_s - $j.result.lap_times_s[0]) | fabs) < 1e-3 and
  (($a.laps[0].gap_to_plan_s - ($j.result.lap_times_s[0] - $p.result.lap_time_s)) | fabs) < 1e-3 and
  ($a.sectors | length) >= 5 and ($a | has("channels") | not)' > /dev/null || fail "analysis JSON line: $a"
grep -q "^sim job $sim on LTO job $lto (plan $(jq -n --argjson p "$plan" '$p.result.lap_time_s * 1000 | round / 1000')" <<< "$out" ||
  fail "analysis header: $(head -n 2 <<< "$out")"
lap_row=$(printf '%.3f' "$(jq -n --argjson a "$a" '$a.laps[0].lap_time_s')")
grep -Eq "^\* +1 +$lap_row " <<< "$out" || fail "the lap table does not show lap 1 at $lap_row s: $out"
[ "$(grep -cE '^ +[0-9]+  (start|T|S)[^ ]* ' <<< "$out")" -eq "$(jq -n --argjson a "$a" '$a.sectors | length')" ] ||
  fail "the sector table does not list every sector: $out"
t1_delta=$(printf '%+.3f' "$(jq -n --argjson a "$a" '[$a.sectors[] | select(.name == "T1")][0].delta_s')")
grep -E '^ +[0-9]+  T1 ' <<< "$out" | grep -qF " $t1_delta " || fail "T1's row does not show its delta $t1_delta: $out"
# --json: the whole analysis, as the server answers it.
"$pitwall" analysis "$sim" --json | jq -S . > "$work/cli.json"
curl -sf "$url/v1/jobs/$sim/analysis" | jq -S . > "$work/server.json"
cmp -s "$work/cli.json" "$work/server.json" || fail "analysis --json is not the server's analysis"
jq -e '(.channels.s_m | length) > 600 and (.gg.points.ax_mps2 | length) > 600' "$work/cli.json" > /dev/null || fail "--json lacks the channels"
"$pitwall" analysis "$sim" --sectors 4 | tail -n 1 | jq -e '.sectors | length == 4' > /dev/null || fail "analysis --sectors 4"
"$pitwall" analysis "$sim" --sector-starts 50,150,250 | tail -n 1 |
  jq -e '[.sectors[].s_start_m] == [0, 50, 150, 250]' > /dev/null || fail "analysis --sector-starts"
lto_out=$("$pitwall" analysis "$lto") || fail "analysis of the LTO job exit $?"
grep -q "^lto job $lto, track 1" <<< "$lto_out" || fail "LTO analysis header: $lto_out"
if grep -q 'plan \[s\]  delta' <<< "$lto_out"; then fail "an LTO job's sectors have no plan column: $lto_out"; fi

set +e
"$pitwall" analysis "$sim" --lap 5 > "$work/lap5.json" 2> "$work/lap5.err"; rc=$?
[ $rc -eq 3 ] && grep -q '"parameter":"lap"' "$work/lap5.json" || fail "a lap not driven: exit $rc, $(cat "$work/lap5.json" "$work/lap5.err")"
"$pitwall" analysis 999 > /dev/null 2> "$work/unknown.err"; rc=$?
[ $rc -eq 3 ] && grep -q "no job with id 999" "$work/unknown.err" || fail "analysis of an unknown job: exit $rc"
"$pitwall" analysis > /dev/null 2>&1; [ $? -eq 2 ] || fail "analysis without a job must exit 2"
set -e
echo "lap commands: ok"
