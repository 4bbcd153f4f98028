#!/usr/bin/env bash
# Checks tests/sanitizer_skip.txt (the unit tests that run in Release only; the sanitizer
# build leaves them out by cmake/PitwallUnitTests.cmake): fails if a name in it is not a `unit`
# test of the Release build BUILD, where ctest lists every test by name.
#   tests/sanitizer_skip_list.sh BUILD
set -euo pipefail
list="$(dirname "$0")/sanitizer_skip.txt"
names=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list" | grep -v '^$')
build=${1:?usage: $0 BUILD}
known=$(ctest --test-dir "$build" -N -L '^unit$' | sed -n 's/^ *Test *#[0-9]*: //p')
missing=$(grep -vxF -f <(printf '%s\n' "$known") <<< "$names" || true)
if [ -n "$missing" ]; then
  echo "FAIL: $list names tests that are not unit tests of $build:" >&2
  echo "$missing" >&2
  exit 1
fi
echo "all $(wc -l <<< "$names") names in $list are unit tests of $build"
