#!/usr/bin/env bash
# The project's test command (README, .ci/run): installs the Debian packages, builds Release
# (warnings as errors) and runs every test, then builds with ASan+UBSan and runs the unit tests
# again under the sanitizers, then a short libFuzzer run of the parsers (tests/fuzz).
# PITWALL_CHECK_PRISTINE=1 / PITWALL_CHECK_IMAGE=1 add the checks on a pristine Debian 12
# (docker/check-pristine.sh, docker/check-image.sh) at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

docker/install-deps.sh

echo "== Release build"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
echo "== Release tests"
ctest --test-dir build --output-on-failure -j"$jobs"
echo "== Browser test (headless Chromium, playwright-core)"
tests/browser/run.sh build/bin/pitwall-server

if [ "${PITWALL_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== ASan+UBSan build"
  # -O1 without debug info: the template-heavy QP tests took minutes per file at -O2 -g under
  # ASan; -O1 keeps the sanitizers' reports useful (frame pointers are kept) at a fraction.
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1" \
        -DPITWALL_SANITIZE=ON -DPITWALL_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  echo "== ASan+UBSan tests"
  # MUMPS/gfortran allocate at start-up in ways LeakSanitizer reports but we do not own.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs"
fi

if [ "${PITWALL_SKIP_FUZZ:-0}" != "1" ]; then
  echo "== Fuzz (libFuzzer + ASan/UBSan, clang; a short run per parser, tests/fuzz/README.md)"
  CXX=clang++ cmake -S . -B build-fuzz -DPITWALL_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build build-fuzz -j"$jobs"
  ctest --test-dir build-fuzz --output-on-failure
fi

# Opt-in, as root, before a release (10-19 min each on the 2-core CI machine; README):
# the README's set-up commands in a pristine Debian 12 chroot, and the Docker image built on it.
if [ "${PITWALL_CHECK_PRISTINE:-0}" = "1" ]; then
  echo "== Pristine Debian 12: README set-up commands in a debootstrap chroot"
  docker/check-pristine.sh
fi
if [ "${PITWALL_CHECK_IMAGE:-0}" = "1" ]; then
  echo "== Pristine Debian 12: docker/Dockerfile built with podman, its binaries run"
  docker/check-image.sh
fi
