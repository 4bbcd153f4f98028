#!/usr/bin/env bash
# The link flags that pkg-config hands to the build (CMakeLists.txt: ipopt, cpp-httplib) must be
# satisfiable from docker/install-deps.sh's list alone: every -lNAME needs a libNAME.so or
# libNAME.a from a package in that list or its dependencies. This is what broke on a pristine
# Debian 12 (issue 13): `pkg-config --libs ipopt` names -llapack -lblas, coinor-libipopt-dev does
# not depend on liblapack-dev or libblas-dev, and a machine that had them anyway hid it.
# docker/check-pristine.sh proves the whole list on a real pristine root; this runs in every ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }
modules=$(sed -n 's/^pkg_check_modules([A-Z_0-9]* REQUIRED IMPORTED_TARGET \(GLOBAL \)\{0,1\}\([a-z0-9_-]*\))$/\2/p' \
            "$root/CMakeLists.txt" "$root"/*/CMakeLists.txt)
[ -n "$modules" ] || fail "no pkg_check_modules(...) found in the CMakeLists.txt files"
packages=$("$root/docker/install-deps.sh" --print)
closure=$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
            --no-replaces --no-enhances $packages 2>/dev/null | grep -v '^ ' | sed 's/:.*//' | sort -u)
checked=0
for module in $modules; do
  for flag in $(pkg-config --libs-only-l "$module"); do
    lib=${flag#-l}
    owners=$( { dpkg -S "*/lib$lib.so" "*/lib$lib.a" 2>/dev/null || true; } | cut -d: -f1 | tr ', ' '\n\n' | sed '/^$/d' | sort -u)
    [ -n "$owners" ] || fail "$module links $flag, but no installed package has lib$lib.so or lib$lib.a"
    found=""
    for o in $owners; do grep -qx "$o" <<< "$closure" && { found=$o; break; }; done
    [ -n "$found" ] || fail "$module links $flag: lib$lib comes from $(echo $owners), none of which docker/install-deps.sh installs (add its -dev package)"
    checked=$((checked + 1))
  done
done
echo "install-deps.sh covers all $checked -l flags of: $(echo $modules)"
