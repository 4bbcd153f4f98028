#!/usr/bin/env bash
# Builds docker/Dockerfile on a pristine Debian 12 and runs what the image ships. No container
# engine can start containers here, so: the debootstrap root of docker/check-pristine.sh is
# imported as docker.io/library/debian:12 (and tagged 12-slim) into a podman store of its own,
# the image is built with `podman build --isolation chroot` from a `git archive` of HEAD (plus a
# stale host build/ folder, a database and node_modules, which .dockerignore must keep out), and
# the built image is mounted (`podman image mount`) and entered with chroot as the user
# `pitwall`: `pitwall lto` solves FSG, `pitwall-server` answers /healthz and serves the web page,
# `mpc-curv --help` runs.
#
#   sudo docker/check-image.sh        (README: how long it takes)
#
# Needs root and Debian's mirror; installs podman with apt-get if missing. The podman store, the
# mounts and every process end with the run (PITWALL_PRISTINE_KEEP=1 keeps the work folder).
set -euo pipefail
{ # the whole script is read before it runs: editing it during a run cannot change that run
repo=$(cd "$(dirname "$0")/.." && pwd)
[ "$(id -u)" -eq 0 ] || { echo "check-image: needs root (podman build, chroot)" >&2; exit 2; }
tarball=${PITWALL_PRISTINE_CACHE:-/var/cache/pitwall}/debian-12-minbase.tar
fsg=$repo/../shared/data/tracks/amz_fssim/FSG.yaml
[ -f "$fsg" ] || { echo "check-image: $fsg not found" >&2; exit 2; }
start=$(date +%s)
step() { echo "== [image $(( $(date +%s) - start ))s] $*"; }

if ! command -v podman >/dev/null; then
  step "installing podman on the host"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends podman >/dev/null
fi
"$repo/docker/check-pristine.sh" --cache-only >/dev/null

work=$(mktemp -d /var/tmp/pitwall-image.XXXXXX)
# A store of its own: the pristine debian:12 never replaces one the host may have, and nothing
# built before is reused. PITWALL_IMAGE_STORE=DIR keeps the store there instead, so a rerun reuses
# the unchanged layers (quick, but then only the first run in DIR starts from nothing).
store=${PITWALL_IMAGE_STORE:-$work/store}
runroot=${PITWALL_IMAGE_STORE:+$PITWALL_IMAGE_STORE.run}
pm=(podman --root "$store" --runroot "${runroot:-$work/run}" --storage-driver overlay)
image=localhost/pitwall:check
cleanup() {
  local rc=$?
  "${pm[@]}" image unmount --all >/dev/null 2>&1 || true
  [ -n "${PITWALL_IMAGE_STORE:-}" ] || "${pm[@]}" rmi --all --force >/dev/null 2>&1 || true
  if grep -q " $work/" /proc/mounts; then
    grep " $work/" /proc/mounts | awk '{print $2}' | sort -r | xargs -r -n1 umount -l || true
  fi
  if [ "${PITWALL_PRISTINE_KEEP:-0}" = "1" ]; then
    echo "check-image: work folder kept in $work" >&2
  elif ! grep -q " $work" /proc/mounts; then
    rm -rf --one-file-system "$work"
  else
    echo "check-image: $work still has mounts, not deleted" >&2
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

step "importing the pristine root as docker.io/library/debian:12 and :12-slim"
"${pm[@]}" import -q "$tarball" docker.io/library/debian:12 >/dev/null
"${pm[@]}" tag docker.io/library/debian:12 docker.io/library/debian:12-slim

step "build context: git archive of HEAD ($(git -C "$repo" rev-parse --short HEAD)) with a stale build/ beside it"
mkdir "$work/src"
git -C "$repo" archive --format=tar HEAD | tar -C "$work/src" -xf -
# What a checkout built as the README says has on top of the committed tree: .dockerignore must
# keep all of it out of the image (a foreign CMakeCache.txt stops the build stage's configure).
mkdir -p "$work/src/build" "$work/src/tests/browser/node_modules/x"
touch "$work/src/build/STALE-FROM-HOST"
printf 'CMAKE_HOME_DIRECTORY:INTERNAL=/somewhere/else\n' > "$work/src/build/CMakeCache.txt"
echo 'not a database' > "$work/src/pitwall.sqlite3"

step "podman build --isolation chroot -f docker/Dockerfile"
"${pm[@]}" build --format docker --isolation chroot --network host -f "$work/src/docker/Dockerfile" -t "$image" "$work/src"

step "running the image's binaries (podman image mount + chroot as user pitwall)"
# The build stage from the layers just built: nothing .dockerignore names may be in /src.
"${pm[@]}" build -q --format docker --isolation chroot --network host --target build -f "$work/src/docker/Dockerfile" \
  -t localhost/pitwall-build:check "$work/src" >/dev/null
bmnt=$("${pm[@]}" image mount localhost/pitwall-build:check)
[ -f "$bmnt/src/CMakeLists.txt" ] || { echo "check-image: build stage has no /src" >&2; exit 1; }
for f in build/STALE-FROM-HOST pitwall.sqlite3 tests/browser/node_modules; do
  [ ! -e "$bmnt/src/$f" ] || { echo "check-image: $f was copied into the build stage" >&2; exit 1; }
done
grep -qx 'CMAKE_HOME_DIRECTORY:INTERNAL=/src' "$bmnt/src/build/CMakeCache.txt" ||
  { echo "check-image: the build stage's CMakeCache.txt is not its own" >&2; exit 1; }
# No test or benchmark was built: the three shipped binaries are all of build/bin.
[ "$(ls "$bmnt/src/build/bin" | sort | tr '\n' ' ')" = "mpc-curv pitwall pitwall-server " ] ||
  { echo "check-image: build/bin has more than the shipped binaries: $(ls "$bmnt/src/build/bin")" >&2; exit 1; }
config=$("${pm[@]}" image inspect "$image")
for want in '8080/healthz' '"User": "pitwall"' '"/usr/local/bin/pitwall-server"'; do
  grep -qF "$want" <<< "$config" || { echo "check-image: image config lacks $want" >&2; exit 1; }
done
mnt=$("${pm[@]}" image mount "$image")
[ -x "$mnt/usr/local/bin/pitwall-server" ] && [ -f "$mnt/usr/share/pitwall/web/index.html" ] ||
  { echo "check-image: the image lacks pitwall-server or the web page" >&2; exit 1; }
mkdir "$work/in"
cp "$fsg" "$work/in/FSG.yaml"
cat > "$work/in/run.sh" <<'EOF'
#!/bin/bash
set -euo pipefail
cd /tmp
summary=$(pitwall lto --track /tmp/in/FSG.yaml --out /tmp/fsg.csv | tail -1)
echo "pitwall lto: $summary"
[ -s /tmp/fsg.csv ]
mpc-curv --help >/dev/null
port=18$(( RANDOM % 900 + 100 ))
PITWALL_HOST=127.0.0.1 PITWALL_PORT=$port PITWALL_DATA_DIR=/tmp/data pitwall-server > /tmp/server.log 2>&1 &
pid=$!
ok=0
for _ in $(seq 1 100); do
  if body=$(curl -fsS "http://127.0.0.1:$port/healthz" 2>/dev/null); then ok=1; break; fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.2
done
page=$(curl -fsS "http://127.0.0.1:$port/" 2>/dev/null || true)
kill "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
if [ "$ok" != 1 ]; then echo "pitwall-server did not answer /healthz" >&2; cat /tmp/server.log >&2; exit 1; fi
echo "healthz: $body"
grep -qi '<html' <<< "$page" || { echo "pitwall-server did not serve the web page" >&2; exit 1; }
EOF
chmod 755 "$work/in" "$work/in/run.sh"; chmod 644 "$work/in/FSG.yaml"
user=$(awk -F: '$1 == "pitwall" {print $3 ":" $4}' "$mnt/etc/passwd")
[ -n "$user" ] || { echo "check-image: the image has no user pitwall" >&2; exit 1; }
# As `docker run` would: the image's user, its PATH and web root; host, port and data folder
# are set by run.sh (loopback, a random port, a tmpfs).
unshare --mount --propagation private --pid --fork /bin/bash -euo pipefail -c '
  mnt=$1 in=$2 user=$3
  mount -t tmpfs -o mode=1777 tmpfs "$mnt/tmp"
  mkdir "$mnt/tmp/in" "$mnt/tmp/data"
  mount --bind -o ro "$in" "$mnt/tmp/in"
  chmod 777 "$mnt/tmp/data"
  mount -t proc proc "$mnt/proc"
  mount -t tmpfs tmpfs "$mnt/dev"
  for d in null zero random urandom; do touch "$mnt/dev/$d"; mount --bind "/dev/$d" "$mnt/dev/$d"; done
  exec chroot --userspec="$user" --groups="${user#*:}" "$mnt" /usr/bin/env -i PATH=/usr/local/bin:/usr/bin:/bin \
    HOME=/var/lib/pitwall PITWALL_WEB_ROOT=/usr/share/pitwall/web /tmp/in/run.sh
' check-image "$mnt" "$work/in" "$user"
step "passed: the image builds on a pristine debian:12 and its binaries run"
exit
}
