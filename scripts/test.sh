#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the full test suite
# (ctest; slow checks are opt-in with SPINSTRIKE_TEST_LABELS, e.g. "slow").
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BUILD_DIR="${SPINSTRIKE_BUILD_DIR:-build}"
cd "$BUILD_DIR"
if [ -n "${SPINSTRIKE_TEST_LABELS:-}" ]; then
  ctest --output-on-failure -j2 -L "${SPINSTRIKE_TEST_LABELS}"
else
  ctest --output-on-failure -j2 -LE "slow"
fi
