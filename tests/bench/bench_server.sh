# Sourced by the benchmarks that time jobs through a real server: a fresh pitwall-server
# --workers 2 in "$work" per run, nothing cached. Needs $bin and $work; sets $pid and $url.
#   start_server TRACK_FILE   starts it and uploads the track (track 1)
#   cpu_seconds               CPU seconds of the server and its reaped children (the workers)

cpu_seconds() {
  awk -v hz="$(getconf CLK_TCK)" '{ print ($14 + $15 + $16 + $17) / hz }' "/proc/$pid/stat"
}

start_server() {
  # The old server's "listening on" line must not be read for the new one.
  rm -rf "$work/data" "$work/out"
  "$bin/pitwall-server" --port 0 --data-dir "$work/data" --workers 2 > "$work/out" 2> "$work/err" &
  pid=$!
  for _ in $(seq 100); do grep -q "listening on" "$work/out" 2> /dev/null && break; sleep 0.1; done
  url=$(sed -n 's/.*listening on \(http:[^ ]*\).*/\1/p' "$work/out")
  curl -sf -F file=@"$1" -F name=track "$url/v1/tracks" > /dev/null
}
