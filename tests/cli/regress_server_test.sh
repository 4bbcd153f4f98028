#!/usr/bin/env bash
# pitwall regress against a real server with --against-db: the first run records history, a
# second passes against it, a run with the worsened car fails and names the case, and the HTML
# report plots the runs. Usage: regress_server_test.sh PITWALL PITWALL_SERVER SUITE_DIR
set -euo pipefail
pitwall=$1 server=$2 suites=$3
. "$(dirname "$0")/test_server.sh"

run() { "$pitwall" regress --server "$url" --against-db --junit "$work/junit.xml" --html "$work/report.html" "$@"; }
run --suite "$suites/ci_smoke.json" > "$work/first.json" 2> "$work/first.err" || fail "first run: $(cat "$work/first.err")"
grep -q '"status":"passed"' "$work/first.json" || fail "first run: $(cat "$work/first.json")"
run --suite "$suites/ci_smoke.json" > "$work/second.json" 2>&1 || fail "second run must pass against the first"
grep -q '"baseline":"run #1"' "$work/second.json" || fail "second run must compare with run #1: $(cat "$work/second.json")"
# The history says which model planned each case (car where the suite's options name none, the
# default; paper for the case that asks for it).
curl -sf "$url/v1/regress-runs?limit=50&suite=ci-smoke" > "$work/history.json" || fail "no history"
jq -e '[.items[] | [.results[].model]] == [range(2) | ["paper", "car", "car", "car"]]' \
  "$work/history.json" > /dev/null ||
  fail "history does not record the model: $(cat "$work/history.json")"
set +e
run --suite "$suites/ci_smoke_worsened.json" > "$work/worse.json" 2> "$work/worse.err"
rc=$?
set -e
[ $rc -eq 1 ] || fail "worsened car must exit 1, got $rc: $(cat "$work/worse.err")"
grep -q 'REGRESSION FSG/gotthard: lap time' "$work/worse.err" || fail "no clear message: $(cat "$work/worse.err")"
grep -q '<failure message="lap time' "$work/junit.xml" || fail "JUnit has no failure"
grep -q '<svg' "$work/report.html" || fail "report has no plot"
grep -q 'REGRESSED' "$work/report.html" || fail "report does not say what regressed"
# The regressed case links to the page's comparison of the baseline's line and the new one,
# and the server compares exactly those two jobs.
link=$(grep -o "href='[^']*#compare=[0-9]*,[0-9]*'" "$work/report.html" | head -1)
[ -n "$link" ] || fail "report does not link the regressed case to a comparison"
case "$link" in "href='$url/#compare="*) ;; *) fail "comparison link not on the server: $link" ;; esac
pair=${link##*#compare=}; pair=${pair%\'}
"$pitwall" compare "${pair%,*}" "${pair#*,}" --server "$url" > "$work/cmp.json" 2>/dev/null || fail "the linked pair does not compare: $(cat "$work/cmp.json")"
grep -q '"delta_s"' "$work/cmp.json" || fail "compare: $(cat "$work/cmp.json")"
# The regressed run is history now: the next run with the worse car says since when.
set +e
run --suite "$suites/ci_smoke_worsened.json" > "$work/again.json" 2>/dev/null
set -e
grep -q '"since":"run #3 (regressed)' "$work/again.json" || fail "since which run: $(cat "$work/again.json")"
echo "regress against a server: ok"
