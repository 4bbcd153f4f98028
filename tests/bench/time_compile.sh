#!/usr/bin/env bash
# A compiler launcher (CMAKE_CXX_COMPILER_LAUNCHER) that appends "CPU_SECONDS WALL_SECONDS OBJECT"
# for every compile to $PITWALL_COMPILE_TIMES; used by tests/bench/ci_time_profile.sh. CPU
# seconds (user + sys of the compiler, from bash's `times`) are what to compare on the shared
# VM: a unit's wall time there grows with the other engineers' builds, its CPU time hardly.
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
if [ -n "${PITWALL_COMPILE_TIMES:-}" ]; then
  # The second line of `times` is the children's user and sys time, e.g. "0m2.345s 0m0.321s".
  # `times` must run in this shell (a pipe or $(...) would run it in a subshell with no children).
  times_file=$(mktemp)
  times > "$times_file"
  cpu=$(sed -n 2p "$times_file" | awk '{for (i = 1; i <= 2; i++) {split($i, t, /[ms]/); s += t[1] * 60 + t[2]}
                                        printf "%.2f", s}')
  rm -f "$times_file"
  echo "$cpu $(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.2f", b - a}') $out" >> "$PITWALL_COMPILE_TIMES"
fi
exit $rc
