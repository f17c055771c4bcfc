#!/usr/bin/env bash
# Configures and builds spinstrike into build/ (or $SPINSTRIKE_BUILD_DIR) with -j2.
# Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${SPINSTRIKE_BUILD_DIR:-build}"
WERROR=OFF
if [ "${CI:-}" = "true" ]; then WERROR=ON; fi
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSPINSTRIKE_WERROR="$WERROR" "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"${SPINSTRIKE_JOBS:-2}"
