#!/usr/bin/env bash
# Installs the Debian 12 packages trotlab builds and runs with, only those missing.
# Idempotent; needs root (or sudo). Used by `make demo` and `make test`.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libsimbody-dev libeigen3-dev libsundials-dev libceres-dev libnlopt-cxx-dev
  libsuitesparse-dev liburdfdom-dev libcli11-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
  slurmctld slurmd slurm-client munge parallel
  chromium libjs-three python3
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: missing packages (${missing[*]}) and not root; run as root" >&2
    exit 2
  fi
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
