#!/usr/bin/env bash
# The main command: installs what is missing, builds, and runs the pipeline on simulated
# data with the built-in defaults. Outputs go to out/ (data) and reports/ (reports).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BIN="${SPINSTRIKE_BUILD_DIR:-build}/apps/spinstrike/spinstrike"
OUT="${SPINSTRIKE_OUT:-out}"
mkdir -p "$OUT" reports

echo "== simulate: the paper's scenario, 300 throws"
"$BIN" simulate --config configs/paper-scenario.yml --out "$OUT/sim" --throws 300 --seed 1
cp "$OUT/sim/summary.md" reports/simulation.md

echo
echo "pipeline done: data in $OUT/, reports in reports/"
