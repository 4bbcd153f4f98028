#!/usr/bin/env bash
# Every test ctest would run in BUILD has a TIMEOUT of at most 15 min, so a hang fails within
# minutes under its own name instead of at CI's 90-minute limit. Reads the list as ctest sees it,
# the tests gtest_discover_tests found included.
#   tests/every_test_has_a_timeout.sh BUILD
set -euo pipefail
build=$1
max_s=900
list=$(ctest --test-dir "$build" --show-only=json-v1)
count=$(jq '.tests | length' <<< "$list")
[ "$count" -gt 0 ] || { echo "FAIL: ctest lists no tests in $build" >&2; exit 1; }
without=$(jq -r '.tests[] | select([.properties[]? | select(.name == "TIMEOUT")] | length == 0)
                 | .name' <<< "$list")
too_long=$(jq -r --argjson max "$max_s" '.tests[] | . as $t | .properties[]?
                 | select(.name == "TIMEOUT" and .value > $max) | "\($t.name) (\(.value) s)"' <<< "$list")
if [ -n "$without" ]; then
  echo "FAIL: tests without a TIMEOUT (set one, or call pitwall_default_test_timeout):" >&2
  echo "$without" >&2
fi
if [ -n "$too_long" ]; then
  echo "FAIL: tests whose TIMEOUT is over $max_s s:" >&2
  echo "$too_long" >&2
fi
[ -z "$without" ] && [ -z "$too_long" ] || exit 1
echo "all $count tests have a TIMEOUT of at most $max_s s"
