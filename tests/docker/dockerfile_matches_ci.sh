#!/usr/bin/env bash
# No Docker engine runs on the CI machines, so the image is never built there. What keeps the
# Dockerfile honest instead: (1) its install and
# configure commands are the ones tests/run.sh runs (tests off), its build the shipped targets,
# (2) every shared library the three binaries load comes from a package of the runtime list
# (install-deps.sh --runtime) or its dependencies, (3) the web page it copies exists.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$1
fail() { echo "FAIL: $*" >&2; exit 1; }
dockerfile=$root/docker/Dockerfile

grep -q '^RUN docker/install-deps.sh$' "$dockerfile" || fail "Dockerfile must run docker/install-deps.sh"
configure=$(grep -o 'cmake -S \. -B build -DCMAKE_BUILD_TYPE=Release' "$root/tests/run.sh" | head -1)
[ -n "$configure" ] || fail "tests/run.sh has no Release configure line"
# The image configures exactly like tests/run.sh, plus one option: no tests (nor benchmarks).
grep -qxF "RUN $configure -DPITWALL_BUILD_TESTS=OFF >/dev/null" "$dockerfile" ||
  fail "Dockerfile's configure must be tests/run.sh's ($configure) plus -DPITWALL_BUILD_TESTS=OFF"
grep -qF 'cmake --build build -j' "$root/tests/run.sh" || fail "tests/run.sh has no build line"
# ...and builds the targets it ships, no more and no fewer: the --target list of the build line
# is the list of binaries the runtime stage copies from the build stage.
targets=$(sed -n 's/^RUN cmake --build build -j"$(nproc)" --target \(.*\)$/\1/p' "$dockerfile")
[ -n "$targets" ] || fail "Dockerfile must build with: cmake --build build -j\"\$(nproc)\" --target ..."
shipped=$(sed -n 's|^COPY --from=build \(.*\) /usr/local/bin/$|\1|p' "$dockerfile" | tr ' ' '\n' |
          sed 's|.*/build/bin/||' | sort | tr '\n' ' ')
[ "$(tr ' ' '\n' <<< "$targets" | sort | tr '\n' ' ')" = "$shipped" ] ||
  fail "Dockerfile builds '$targets' but ships '$shipped'"
[ -f "$root/.dockerignore" ] || fail ".dockerignore missing: a host build/ folder would be copied into the image"
for pattern in 'build*' '**/node_modules' '**/*.db' '**/*.sqlite3'; do
  grep -qxF "$pattern" "$root/.dockerignore" || fail ".dockerignore does not exclude $pattern"
done
[ -f "$root/clients/web/index.html" ] || fail "clients/web/index.html missing"

runtime=$("$root/docker/install-deps.sh" --runtime --print)
closure=$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
            --no-replaces --no-enhances $runtime 2>/dev/null | grep -v '^ ' | sed 's/:.*//' | sort -u)
# What debian:12-slim has before anything is installed (Priority: required).
base=$(dpkg-query -W -f='${Package} ${Priority}\n' | awk '$2 == "required" {print $1}')
for exe in $targets; do
  [ -x "$bin/$exe" ] || fail "$bin/$exe not built"
  for lib in $(ldd "$bin/$exe" | awk '/=> \// {print $3}'); do
    pkg=$(dpkg -S "$(readlink -f "$lib")" 2>/dev/null | head -1 | cut -d: -f1) || true
    [ -z "$pkg" ] && pkg=$(dpkg -S "$lib" 2>/dev/null | head -1 | cut -d: -f1) || true
    [ -n "$pkg" ] || fail "$exe loads $lib, which no Debian package owns"
    if ! grep -qx "$pkg" <<< "$closure" && ! grep -qx "$pkg" <<< "$base"; then
      fail "$exe needs $lib from $pkg, which the runtime image would not have: add it to install-deps.sh --runtime"
    fi
  done
done
echo "Dockerfile matches CI; runtime packages cover every library of the three binaries"
