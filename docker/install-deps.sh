#!/usr/bin/env bash
# Installs every Debian 12 package Pitwall needs to build, test and run.
# Used by the README, by .ci/run and by docker/Dockerfile, so all three agree.
set -euo pipefail
# Checked on a pristine `debootstrap --variant=minbase bookworm` root by docker/check-pristine.sh:
# coinor-libipopt-dev does not depend on liblapack-dev/libblas-dev although `pkg-config --libs
# ipopt` names -llapack -lblas; curl (the README's examples, the health check) and
# ca-certificates (https for git and npm) are not in such a root either. postgresql-15 is for the
# tests only: the storage contract tests start a throwaway server of their own.
packages=(
  build-essential cmake pkg-config git ca-certificates curl
  coinor-libipopt-dev liblapack-dev libblas-dev libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev
  libsqlite3-dev libpq-dev libcpp-httplib-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev jq nginx-light clang libclang-rt-dev
  postgresql-15
)
# --runtime: only what the built binaries need to run (the slim Docker image).
runtime_packages=(
  coinor-libipopt1v5 libyaml-cpp0.7 libsqlite3-0 libpq5 libcpp-httplib0.11 libssl3 ca-certificates
  curl
)
if [ "${1:-}" = "--runtime" ]; then packages=("${runtime_packages[@]}"); shift; fi
if [ "${1:-}" = "--print" ]; then printf '%s\n' "${packages[@]}"; exit 0; fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
if [ -n "${PITWALL_APT_CLEAN:-}" ]; then $SUDO rm -rf /var/lib/apt/lists/*; fi
