#!/usr/bin/env bash
# Installs the Debian packages spinstrike builds with. Idempotent and non-interactive:
# installs only what is missing. Needs root (or sudo) on Debian 12.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libopencv-dev libceres-dev libsuitesparse-dev
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev libfccp-dev
  libfuzzylite-dev fuzzylite opencv-doc
  libplplot-dev plplot-driver-cairo
  clang libclang-rt-14-dev
  libboost-dev
  libyaml-cpp-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
