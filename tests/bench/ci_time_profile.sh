#!/usr/bin/env bash
# Where a build and its tests spend their time: a fresh build in BUILD (configured with the
# extra cmake arguments given) with every compile timed, then its ctest (-j nproc, or LABEL's
# tests only) with JUnit times. Prints the build's and the tests' wall time, the 15 slowest
# translation units, the compile CPU-seconds per target, and the 15 slowest tests.
#   tests/bench/ci_time_profile.sh BUILD [--label LABEL] [--target T]... [-- CMAKE_ARGS...]
#   tests/bench/ci_time_profile.sh /tmp/prof-release -- -DCMAKE_BUILD_TYPE=Release
# Wall times depend on what else the machine runs: say so when you quote them. A unit's CPU
# seconds (tests/bench/time_compile.sh) hardly do; compare those.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
[ $# -ge 1 ] || { sed -n '2,8p' "$0" >&2; exit 2; }
build=$1; shift
label=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --label) label=$2; shift 2 ;;
    --target) targets+=(--target "$2"); shift 2 ;;
    --) shift; break ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
rm -rf "$build"
mkdir -p "$build"
times=$build/compile_times.txt
: > "$times"
cmake -S "$repo" -B "$build" -DCMAKE_CXX_COMPILER_LAUNCHER="$repo/tests/bench/time_compile.sh" "$@" >/dev/null
t0=$(date +%s)
PITWALL_COMPILE_TIMES=$times cmake --build "$build" -j"$(nproc)" "${targets[@]}" >/dev/null
t1=$(date +%s)
ctest_args=(--test-dir "$build" -j"$(nproc)" --output-junit "$build/ctest.xml")
[ -n "$label" ] && ctest_args+=(-L "$label")
ctest "${ctest_args[@]}" >/dev/null || echo "(some tests failed)"
t2=$(date +%s)
echo "build $((t1 - t0)) s wall, $(awk '{s += $1} END {printf "%.0f", s}' "$times") CPU-s of compiles; tests $((t2 - t1)) s wall; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "-- slowest translation units (CPU-s, wall s)"
sort -rn "$times" | head -15 | sed 's|CMakeFiles/||'
echo "-- compile CPU-seconds per target"
awk '{n = split($3, p, "/"); t = p[n - 1]; for (i = 1; i < n; i++) if (p[i] ~ /\.dir$/) t = p[i]; s[t] += $1}
     END {for (k in s) printf "%8.1f %s\n", s[k], k}' "$times" | sort -rn | head -15
echo "-- slowest tests (s)"
grep -o '<testcase [^>]*' "$build/ctest.xml" |
  sed -n 's/.*name="\([^"]*\)".*time="\([^"]*\)".*/\2 \1/p' | sort -rn | head -15
