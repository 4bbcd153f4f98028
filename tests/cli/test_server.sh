# Sourced by the CLI tests that need a server: starts "$server" on a free port in a temporary
# folder, sets $work, $url and PITWALL_SERVER, and stops the server and removes $work on exit.
# Extra server flags: $server_flags.
work=$(mktemp -d)
server_pid=""
cleanup() { [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# shellcheck disable=SC2086
"$server" --port 0 --data-dir "$work/data" ${server_flags:-} > "$work/server.out" 2> "$work/server.err" &
server_pid=$!
for _ in $(seq 100); do grep -q "listening on" "$work/server.out" 2>/dev/null && break; sleep 0.1; done
url=$(sed -n 's/.*listening on \(http:[^ ]*\).*/\1/p' "$work/server.out")
[ -n "$url" ] || fail "server did not start: $(cat "$work/server.err")"
export PITWALL_SERVER=$url
