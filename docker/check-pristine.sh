#!/usr/bin/env bash
# Proves that the README's set-up commands work on a pristine Debian 12: makes a fresh
# `debootstrap --variant=minbase bookworm` root (cached as a tarball, unpacked anew every run),
# puts a `git archive` of HEAD in /work/pitwall and a copy of ../shared/data in /work/shared/data,
# and inside it, with chroot, runs
#   docker/install-deps.sh && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build
# (by default only the shipped targets pitwall-server, pitwall, mpc-curv), then solves FSG with
# `pitwall lto`, starts `pitwall-server` on a loopback port and asks it for /healthz with curl.
#
#   sudo docker/check-pristine.sh           # the shipped targets (see README for the time)
#   sudo docker/check-pristine.sh --tests   # the README's test command alone: tests/run.sh, end to end
#   sudo docker/check-pristine.sh --full    # both README commands: full build, server, then tests/run.sh
#   sudo docker/check-pristine.sh --cache-only   # only make the cached root tarball (docker/check-image.sh)
#
# Needs root (debootstrap, chroot, mounts) and Debian's mirror. Everything runs in its own mount
# and PID namespace, so no mount and no process outlives the run; the root is deleted at the end
# (PITWALL_PRISTINE_KEEP=1 keeps it). PITWALL_PRISTINE_CACHE (default /var/cache/pitwall) holds
# the root tarball; PITWALL_PRISTINE_REFRESH=1 makes it again. Exit 0 only if every step passed.
set -euo pipefail
{ # the whole script is read before it runs: editing it during a run cannot change that run
repo=$(cd "$(dirname "$0")/.." && pwd)
mode=shipped
case "${1:-}" in
  "") ;;
  --tests) mode=tests ;;
  --full) mode=full ;;
  --cache-only) mode=cache ;;
  *) echo "usage: $0 [--tests|--full|--cache-only]" >&2; exit 2 ;;
esac
[ "$(id -u)" -eq 0 ] || { echo "check-pristine: needs root (debootstrap, chroot)" >&2; exit 2; }
cache=${PITWALL_PRISTINE_CACHE:-/var/cache/pitwall}
tarball=$cache/debian-12-minbase.tar
mirror=${PITWALL_PRISTINE_MIRROR:-http://deb.debian.org/debian}
shared=$repo/../shared/data
[ -d "$shared" ] || { echo "check-pristine: $shared not found" >&2; exit 2; }
start=$(date +%s)
step() { echo "== [pristine $(( $(date +%s) - start ))s] $*"; }

work=$(mktemp -d /var/tmp/pitwall-pristine.XXXXXX)
root=$work/root
cleanup() {
  local rc=$?
  # The mounts live in the namespace of the chrooted run and are gone with it; this only
  # guards against a kill between the mount and the namespace's end.
  if grep -q " $root/" /proc/mounts; then
    grep " $root/" /proc/mounts | awk '{print $2}' | sort -r | xargs -r -n1 umount -l || true
  fi
  if [ "${PITWALL_PRISTINE_KEEP:-0}" = "1" ]; then
    echo "check-pristine: root kept in $root" >&2
  elif ! grep -q " $root" /proc/mounts; then
    rm -rf --one-file-system "$work"
  else
    echo "check-pristine: $root still has mounts, not deleted" >&2
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if [ ! -s "$tarball" ] || [ "${PITWALL_PRISTINE_REFRESH:-0}" = "1" ]; then
  if ! command -v debootstrap >/dev/null; then
    step "installing debootstrap on the host"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
  fi
  step "debootstrap --variant=minbase bookworm (cached in $tarball)"
  mkdir -p "$cache"
  debootstrap --variant=minbase bookworm "$work/boot" "$mirror" > "$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log" >&2; exit 1; }
  tmp=$(mktemp "$tarball.XXXXXX")
  tar -C "$work/boot" --numeric-owner -cf "$tmp" .
  chmod 644 "$tmp"
  mv "$tmp" "$tarball"
  rm -rf --one-file-system "$work/boot"
fi

if [ "$mode" = cache ]; then echo "$tarball"; exit 0; fi

step "unpacking the pristine root"
mkdir "$root"
tar -C "$root" --numeric-owner -xf "$tarball"
mkdir -p "$root/work/pitwall" "$root/work/shared"
git -C "$repo" archive --format=tar HEAD | tar -C "$root/work/pitwall" -xf -
cp -a "$shared" "$root/work/shared/data"
# The host's way out to Debian's mirror and npm, nothing of Pitwall's: its resolver and the local
# CA certificates it trusts (e.g. a TLS-intercepting proxy's), which update-ca-certificates adds
# to the root's bundle when install-deps.sh installs ca-certificates.
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
if compgen -G '/usr/local/share/ca-certificates/*.crt' >/dev/null; then
  mkdir -p "$root/usr/local/share/ca-certificates"
  cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/"
fi
echo "source: $(git -C "$repo" rev-parse --short HEAD) (committed tree only; local changes are not in it)"

# What runs inside the chroot: the README's commands, nothing the root does not bring itself,
# with an empty environment (none of the host's PITWALL_* or PATH; only NODE_EXTRA_CA_CERTS, if
# set, for npm behind the same proxy).
if [ "$mode" = full ]; then
  build='cmake --build build -j"$(nproc)"'
else
  build='cmake --build build -j"$(nproc)" --target pitwall-server pitwall mpc-curv'
fi
cat > "$root/work/check.sh" <<EOF
#!/bin/bash
set -euo pipefail
export HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8
cd /work/pitwall
start=\$(date +%s)
step() { echo "== [chroot \$(( \$(date +%s) - start ))s] \$*"; }
if [ "$mode" = tests ]; then
  # A new user's second README command on a machine that has seen nothing else.
  step "tests/run.sh"
  tests/run.sh
  step "done"
  exit 0
fi
step "docker/install-deps.sh"
docker/install-deps.sh
step "cmake configure"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
step "$build"
$build
step "pitwall lto on FSG"
# exit 0 only when solved and the file is written (README: exit codes)
summary=\$(build/bin/pitwall lto --track ../shared/data/tracks/amz_fssim/FSG.yaml --out /tmp/fsg.csv | tail -1)
echo "\$summary"
[ -s /tmp/fsg.csv ]
step "pitwall-server and GET /healthz"
port=18\$(( RANDOM % 900 + 100 ))
build/bin/pitwall-server --host 127.0.0.1 --port "\$port" --db /tmp/pitwall.sqlite3 > /tmp/server.log 2>&1 &
pid=\$!
ok=0
for _ in \$(seq 1 100); do
  if body=\$(curl -fsS "http://127.0.0.1:\$port/healthz" 2>/dev/null); then ok=1; break; fi
  kill -0 "\$pid" 2>/dev/null || break
  sleep 0.2
done
kill "\$pid" 2>/dev/null || true
wait "\$pid" 2>/dev/null || true
if [ "\$ok" != 1 ]; then echo "pitwall-server did not answer /healthz" >&2; cat /tmp/server.log >&2; exit 1; fi
echo "healthz: \$body"
if [ "$mode" = full ]; then
  step "tests/run.sh"
  tests/run.sh
fi
step "done"
EOF
chmod +x "$root/work/check.sh"

step "chroot: README set-up commands ($mode)"
# A private mount namespace and PID namespace: the mounts and every process started inside
# (apt, the build, the server) end with it.
unshare --mount --propagation private --pid --fork /bin/bash -euo pipefail -c '
  root=$1
  mount -t proc proc "$root/proc"
  mount -t sysfs sysfs "$root/sys"
  mount -t devpts -o newinstance,ptmxmode=0666 devpts "$root/dev/pts"
  mount -t tmpfs tmpfs "$root/dev/shm"
  mount -t tmpfs tmpfs "$root/tmp"
  exec chroot "$root" /usr/bin/env -i TERM=dumb ${NODE_EXTRA_CA_CERTS:+NODE_EXTRA_CA_CERTS=$NODE_EXTRA_CA_CERTS} /work/check.sh
' check-pristine "$root"
step "passed: the README's set-up commands work on a pristine Debian 12 ($mode)"
exit
}
