#!/usr/bin/env bash
# Every subcommand answers --help and -h with its own usage on stdout and exit 0; pitwall
# --help lists them all; --version prints the version the server stamps on race lines.
# Usage: help_test.sh PITWALL PITWALL_SERVER MPC_CURV
set -euo pipefail
pitwall=$1 server=$2 car=$3
fail() { echo "FAIL: $*" >&2; exit 1; }

commands="track vehicle lto sim identify identify-job sweep frontier submit status wait fetch jobs compare log analysis regress"
all=$("$pitwall" --help) || fail "pitwall --help exit $?"
for c in $commands; do
  for h in --help -h; do
    out=$("$pitwall" "$c" "$h" 2>/dev/null) || fail "pitwall $c $h exit $?"
    # The first line without a pipe: with pipefail, `echo | head -1` fails at random once the
    # text needs two writes and head has already gone (SIGPIPE).
    [ "${out%%$'\n'*}" = "usage:" ] || fail "pitwall $c $h: no usage line: $out"
    grep -q "pitwall $c" <<< "$out" || fail "pitwall $c $h does not show its own synopsis: $out"
    grep -q "pitwall $c" <<< "$all" || fail "pitwall --help does not list $c"
  done
  # Another command's synopsis means the text is not this command's own.
  other=$([ "$c" = lto ] && echo sim || echo lto)
  if grep -q "pitwall $other --track" <<< "$("$pitwall" "$c" --help)"; then fail "pitwall $c --help shows $other"; fi
done
# The commands that talk to a server say how to name it; the local ones do not.
for c in submit status wait fetch jobs compare log analysis sweep frontier identify-job; do
  grep -q 'PITWALL_SERVER' <<< "$("$pitwall" "$c" --help)" || fail "pitwall $c --help does not say how to reach the server"
done
if grep -q 'PITWALL_SERVER' <<< "$("$pitwall" lto --help)"; then fail "pitwall lto --help talks of a server"; fi
# --help wins over other arguments, even ones that would be a usage error.
"$pitwall" lto --nodes x --help > /dev/null || fail "lto --nodes x --help must print help"
# An unknown option still is a usage error, and names the option.
set +e
err=$("$pitwall" lto --bogus 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "lto --bogus exit $rc"
echo "$err" | grep -q -- "--bogus" || fail "lto --bogus does not name the option: $err"
# A flag given a value is refused, not read as the flag (--grip-observer=off would turn it on).
set +e
err=$("$pitwall" sim --track t --raceline r --grip-observer=off 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "sim --grip-observer=off exit $rc"
echo "$err" | grep -q -- "takes no value" || fail "sim --grip-observer=off: $err"

version=$("$pitwall" --version) || fail "--version exit $?"
echo "$version" | grep -Eqx '[0-9]+\.[0-9]+\.[0-9]+\+[0-9A-Za-z.-]+' || fail "--version prints '$version'"

"$server" --help | head -1 | grep -q 'usage: pitwall-server' || fail "pitwall-server --help"
"$car" --help | head -1 | grep -q 'usage' || fail "mpc-curv --help"
echo "help: ok"
