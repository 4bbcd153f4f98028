#!/bin/sh
# mpc-curv reads its race line again on SIGHUP (docs/car.md, "Reloading the race line on SIGHUP"),
# here while it waits for its next state (its input open and silent, as a car's between laps):
#   1. SIGHUP: the start's file is loaded again, the reply names the signal and after_seq 0;
#   2. load_line OTHER: loaded, seq 1;
#   3. SIGHUP: OTHER (the last path load_line named) is loaded again, after_seq 1;
#   4. OTHER broken, SIGHUP: line_rejected naming the file's problem, the old line stays;
#   5. a FIFO in its place, SIGHUP: refused as not a regular file, without blocking;
#   6. SIGTERM still ends the wait at once: exit 143 and the statistics.
# usage: sighup_reload_test.sh MPC_CURV TRACK RACE_LINE
set -u
bin=$1
track=$2
line=$3
d=$(mktemp -d)
pid=
cleanup() {
  [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null
  rm -rf "$d"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  echo "--- stdout"; cat "$d/out"
  echo "--- stderr"; cat "$d/err"
  exit 1
}
# Waits up to 10 s for the file to have $2 lines.
wait_lines() {
  i=0
  while [ "$(wc -l < "$1")" -lt "$2" ]; do
    i=$((i + 1))
    [ $i -gt 200 ] && fail "no line $2 in $1 within 10 s"
    sleep 0.05
  done
}
cp "$line" "$d/start.tum"
cp "$line" "$d/other.tum"
mkfifo "$d/in"
: > "$d/out"
: > "$d/err"
"$bin" --track "$track" --raceline "$d/start.tum" < "$d/in" > "$d/out" 2> "$d/err" &
pid=$!
exec 3> "$d/in"
i=0
until grep -q '"event":"ready"' "$d/err"; do
  i=$((i + 1))
  [ $i -gt 1200 ] && fail "no ready line within 60 s"
  sleep 0.05
done

kill -HUP "$pid"
wait_lines "$d/out" 1
sed -n 1p "$d/out" | grep -q "^{\"type\":\"line_loaded\",\"signal\":\"SIGHUP\",\"after_seq\":0,\"ok\":true,\"path\":\"$d/start.tum\",\"points\":[1-9]" ||
  fail "reply 1 is not the start's line loaded on SIGHUP"

printf '{"type":"load_line","path":"%s"}\n' "$d/other.tum" >&3
wait_lines "$d/out" 2
sed -n 2p "$d/out" | grep -q "^{\"type\":\"line_loaded\",\"seq\":1,\"ok\":true,\"path\":\"$d/other.tum\"" ||
  fail "reply 2 is not load_line's"

kill -HUP "$pid"
wait_lines "$d/out" 3
sed -n 3p "$d/out" | grep -q "^{\"type\":\"line_loaded\",\"signal\":\"SIGHUP\",\"after_seq\":1,\"ok\":true,\"path\":\"$d/other.tum\"" ||
  fail "reply 3 does not reload the path load_line named"

printf '# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\n0.0; 1.0; oops\n' > "$d/broken.tum"
mv "$d/broken.tum" "$d/other.tum"
kill -HUP "$pid"
wait_lines "$d/out" 4
sed -n 4p "$d/out" | grep -q "^{\"type\":\"line_rejected\",\"signal\":\"SIGHUP\",\"after_seq\":1,\"ok\":false,\"path\":\"$d/other.tum\",\"error\":\"line 2: expected 7 fields" ||
  fail "reply 4 does not reject the broken file naming its fault"
grep -q "SIGHUP after seq 1: race line '$d/other.tum' not loaded, the old one stays: line 2" "$d/err" ||
  fail "stderr does not report the refused reload"

rm "$d/other.tum"
mkfifo "$d/other.tum"
kill -HUP "$pid"
wait_lines "$d/out" 5
sed -n 5p "$d/out" | grep -q '^{"type":"line_rejected","signal":"SIGHUP".*not a regular file' ||
  fail "reply 5 does not refuse the FIFO"

kill -TERM "$pid"
wait "$pid"
rc=$?
pid=
[ "$rc" -eq 143 ] || fail "exit code $rc after SIGTERM, expected 143"
tail -n 1 "$d/err" | grep -q '"event":"deadline_stats","steps":0' || fail "no statistics after SIGTERM"
echo "ok: 5 replies, exit 143"
