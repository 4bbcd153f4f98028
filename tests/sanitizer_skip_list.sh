#!/usr/bin/env bash
# Reads tests/sanitizer_skip.txt (the unit tests that run in Release only).
#   tests/sanitizer_skip_list.sh regex        prints ctest's -E regex for them
#   tests/sanitizer_skip_list.sh check BUILD  fails if a name is not a `unit` test of BUILD
set -euo pipefail
list="$(dirname "$0")/sanitizer_skip.txt"
names=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list" | grep -v '^$')
case "${1:-}" in
  regex)
    # Test names are letters, digits, `_`, `/` and `.`: only the dots need escaping.
    echo "^($(sed 's/\./\\./g' <<< "$names" | paste -sd'|'))\$"
    ;;
  check)
    build=${2:?usage: $0 check BUILD}
    known=$(ctest --test-dir "$build" -N -L '^unit$' | sed -n 's/^ *Test *#[0-9]*: //p')
    missing=$(grep -vxF -f <(printf '%s\n' "$known") <<< "$names" || true)
    if [ -n "$missing" ]; then
      echo "FAIL: $list names tests that are not unit tests of $build:" >&2
      echo "$missing" >&2
      exit 1
    fi
    echo "all $(wc -l <<< "$names") names in $list are unit tests of $build"
    ;;
  *)
    echo "usage: $0 regex | check BUILD" >&2
    exit 2
    ;;
esac
