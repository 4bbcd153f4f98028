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
set +e
run --suite "$suites/ci_smoke_worsened.json" > "$work/worse.json" 2> "$work/worse.err"
rc=$?
set -e
[ $rc -eq 1 ] || fail "worsened car must exit 1, got $rc: $(cat "$work/worse.err")"
grep -q 'REGRESSION FSG/gotthard: lap time' "$work/worse.err" || fail "no clear message: $(cat "$work/worse.err")"
grep -q '<failure message="lap time' "$work/junit.xml" || fail "JUnit has no failure"
grep -q '<svg' "$work/report.html" || fail "report has no plot"
grep -q 'REGRESSED' "$work/report.html" || fail "report does not say what regressed"
# The regressed run is history now: the next run with the worse car says since when.
set +e
run --suite "$suites/ci_smoke_worsened.json" > "$work/again.json" 2>/dev/null
set -e
grep -q '"since":"run #3 (regressed)' "$work/again.json" || fail "since which run: $(cat "$work/again.json")"
echo "regress against a server: ok"
