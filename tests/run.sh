#!/usr/bin/env bash
# The project's test command (README, .ci/run): installs the Debian packages, builds Release
# (warnings as errors) and runs every test, the browser test among them; then builds the unit
# tests with ASan+UBSan and runs them again under the sanitizers. A short libFuzzer run of the
# parsers (tests/fuzz) comes first, right after the packages. Ends with the time of each stage (also when a stage fails).
# PITWALL_SKIP_SANITIZERS=1 / PITWALL_SKIP_FUZZ=1 leave those stages out;
# PITWALL_CHECK_PRISTINE=1 / PITWALL_CHECK_IMAGE=1 add the checks on a pristine Debian 12
# (docker/check-pristine.sh, docker/check-image.sh) at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

run_start=$(date +%s)
stage_names=()
stage_seconds=()
stage_name=""
stage_start=0
stage() {
  end_stage
  stage_name=$1
  stage_start=$(date +%s)
  echo "== $stage_name"
}
end_stage() {
  if [ -n "$stage_name" ]; then
    stage_names+=("$stage_name")
    stage_seconds+=("$(( $(date +%s) - stage_start ))")
    stage_name=""
  fi
}
summary() {
  local rc=$?
  # A failed stage must not leave the background sanitizer build running.
  if [ -n "${asan_pid:-}" ]; then kill -- -"$asan_pid" 2>/dev/null || true; fi
  if [ -n "$stage_name" ] && [ "$rc" -ne 0 ]; then stage_name="$stage_name (FAILED)"; fi
  end_stage
  echo "== Stage times (load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"
  for i in "${!stage_names[@]}"; do
    printf '%6d s  %s\n' "${stage_seconds[$i]}" "${stage_names[$i]}"
  done
  printf '%6d s  total\n' "$(( $(date +%s) - run_start ))"
  exit "$rc"
}
trap summary EXIT

stage "Debian packages (docker/install-deps.sh)"
docker/install-deps.sh

# The fuzz build comes first: it compiles the parsers from a source list of its own
# (tests/fuzz/CMakeLists.txt), and a source that list misses fails its link two minutes in,
# not after the half hour the other stages take.
if [ "${PITWALL_SKIP_FUZZ:-0}" != "1" ]; then
  stage "Fuzz (libFuzzer + ASan/UBSan, clang; a short run per parser, tests/fuzz/README.md)"
  CXX=clang++ cmake -S . -B build-fuzz -DPITWALL_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build build-fuzz -j"$jobs"
  ctest --test-dir build-fuzz --output-on-failure -j"$jobs"
fi

stage "Release build"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
sanitizers=1
[ "${PITWALL_SKIP_SANITIZERS:-0}" = "1" ] && sanitizers=0
# The sanitizer build runs in the background, niced, while the Release tests and the browser
# test run: those wait on servers, PostgreSQL and Chromium for much of their time, and the
# build fills those gaps (about 4 of its 9 min on 2 cores) instead of waiting for them. The
# sanitizers run every unit test (ctest label `unit`: the solver's, the storage and API
# handlers', the car binary's parts); the integration, CLI, car-binary and browser tests run
# in Release only. -O1 without debug info keeps the sanitizers' reports useful (frame pointers
# are kept) at a fraction of -O2 -g's compile time. clang, not GCC: the same units with ASan and
# UBSan cost it 20-37% less CPU to compile (the fuzz stage uses it already), and its warnings
# are errors too, so the code is held to both compilers.
asan_pid=""
asan_log=build/asan-build.log
if [ "$sanitizers" = 1 ]; then
  echo "== ASan+UBSan build of the unit tests: started in the background (log: $asan_log)"
  setsid bash -c '
    start=$(date +%s)
    CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1" \
          -DPITWALL_SANITIZE=ON -DPITWALL_BUILD_BENCHMARKS=OFF >/dev/null &&
      nice -n 10 cmake --build build-asan -j"$1" \
        --target pitwall_unit_tests pitwall_service_tests car_unit_tests
    rc=$?
    echo "$(( $(date +%s) - start ))" > build/asan-build.seconds
    exit $rc' asan_build "$jobs" >"$asan_log" 2>&1 &
  asan_pid=$!
fi

stage "Release tests (every ctest)"
ctest --test-dir build --output-on-failure -j"$jobs"
stage "Browser test (headless Chromium, playwright-core)"
tests/browser/run.sh build/bin/pitwall-server

if [ "$sanitizers" = 1 ]; then
  stage "ASan+UBSan build of the unit tests: the rest after the tests above"
  asan_rc=0
  wait "$asan_pid" || asan_rc=$?
  asan_pid=""
  echo "(the whole build took $(cat build/asan-build.seconds 2>/dev/null || echo '?') s wall, in the background from the Release tests on)"
  if [ "$asan_rc" -ne 0 ]; then
    tail -n 60 "$asan_log"
    echo "ASan+UBSan build failed (rc $asan_rc); whole log: $asan_log" >&2
    exit "$asan_rc"
  fi
  stage "ASan+UBSan unit tests"
  # MUMPS/gfortran allocate at start-up in ways LeakSanitizer reports but we do not own.
  # The sanitizer build registers one ctest per test suite, without the laps and solves of
  # tests/sanitizer_skip.txt (20 s to over a minute each under the sanitizers, whose code
  # shorter tests run too; they run in Release above): cmake/PitwallUnitTests.cmake.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -L '^unit$'
fi

# Opt-in, as root, before a release (README): the README's commands in a pristine Debian 12
# chroot, and the Docker image built on it.
if [ "${PITWALL_CHECK_PRISTINE:-0}" = "1" ]; then
  stage "Pristine Debian 12: README set-up commands in a debootstrap chroot"
  docker/check-pristine.sh
fi
if [ "${PITWALL_CHECK_IMAGE:-0}" = "1" ]; then
  stage "Pristine Debian 12: docker/Dockerfile built with podman, its binaries run"
  docker/check-image.sh
fi
