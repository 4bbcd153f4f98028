#!/usr/bin/env bash
# mpc-curv --realtime / --cpu through the real binary (clients/car/realtime.hpp).
#   tests/car/realtime_binary_test.sh MPC_CURV TRACK RACELINE WORKDIR
# With --realtime 10 --cpu 0 the ready line says SCHED_FIFO at 10, memory locked, core 0, and both
# states get their command; where the system refuses (no CAP_SYS_NICE or CAP_IPC_LOCK, a
# container's real-time budget of 0) the binary stops before the first state, exit 3, naming the
# call and what to grant. --cpu with a core the machine lacks is exit 3 naming it, no command out.
set -u
car=$1 track=$2 line=$3 work=$4
state() { printf '{"t":%s,"x":0,"y":0,"psi":0,"vx":0,"vy":0,"r":0,"delta":0,"T":0}\n' "$1"; }
{ state 0; state 0.025; } | "$car" --track "$track" --raceline "$line" --realtime 10 --cpu 0 \
  >"$work/rt.out" 2>"$work/rt.err"
rc=$?
cat "$work/rt.err"
fail() { echo "FAIL: $*"; exit 1; }
if [ $rc -eq 0 ]; then
  head -n 1 "$work/rt.err" |
    grep -q '"scheduler":{"policy":"SCHED_FIFO","priority":10,"memory_locked":true,"cpu":0}' ||
    fail "the ready line does not say SCHED_FIFO 10, memory locked, cpu 0"
  [ "$(grep -c '"seq"' "$work/rt.out")" -eq 2 ] || fail "not one command per state"
  echo "SCHED_FIFO taken"
else
  [ $rc -eq 3 ] || fail "exit $rc, expected 0 or 3"
  grep -Eq -- '--realtime 10: (mlockall|sched_setscheduler\(SCHED_FIFO\)): .*(CAP_IPC_LOCK|CAP_SYS_NICE)' \
    "$work/rt.err" || fail "the refusal does not name the call and the capability"
  [ ! -s "$work/rt.out" ] || fail "commands were written after a refused --realtime"
  echo "SCHED_FIFO refused by this system, and said so"
fi
out=$("$car" --track "$track" --raceline "$line" --cpu 1000 </dev/null 2>&1)
rc=$?
echo "$out"
[ $rc -eq 3 ] || fail "--cpu 1000: exit $rc, expected 3"
echo "$out" | grep -q -- '--cpu 1000: sched_setaffinity: Invalid argument' ||
  fail "--cpu 1000: the message does not name the option and the call"
echo ok
