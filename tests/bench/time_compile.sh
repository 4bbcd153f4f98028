#!/usr/bin/env bash
# A compiler launcher (CMAKE_CXX_COMPILER_LAUNCHER) that appends "SECONDS OBJECT" for every
# compile to $PITWALL_COMPILE_TIMES; used by tests/bench/ci_time_profile.sh.
start=$(date +%s.%N)
"$@"
rc=$?
end=$(date +%s.%N)
out=""
prev=""
for arg in "$@"; do
  [ "$prev" = "-o" ] && out=$arg
  prev=$arg
done
[ -n "${PITWALL_COMPILE_TIMES:-}" ] && echo "$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.2f", b - a}') $out" >> "$PITWALL_COMPILE_TIMES"
exit $rc
