#!/usr/bin/env bash
# Evidence run of issue 5 (docs/predict.md "Results"): simulated paper scenario, 60 fps,
# default noise, 1000 throws (~500 per spin class: ~385 train / ~115 test), a seed not used
# in development; labels replaced by the simulator's exact crossing; physics constants
# fitted on ANOTHER simulated run. Regenerates reports/predict/ (evaluate-dataset.md, plots,
# fit-regressors.md, truth.md: the predictors against the exact crossing, the gross misses and
# the x_hp error decomposition, from evaluate-dataset --truth).
#   scripts/predict-evidence.sh [OUT (default out/predict-evidence)] [SEED (default 20261216)]
# Steps whose output exists are skipped (delete OUT to redo everything).
# SCENARIO=FILE (default configs/paper-scenario.yml) and REPORT_DIR=DIR (default
# reports/predict) run the same evidence on another scenario, e.g. the sensitivity run of
# docs/predict.md (the real launcher's spin rates).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SPINSTRIKE_BUILD_DIR:-build}/apps/spinstrike/spinstrike"
OUT="${1:-out/predict-evidence}"
SEED="${2:-20261216}"
REP="${REPORT_DIR:-reports/predict}"
SCENARIO="${SCENARIO:-configs/paper-scenario.yml}"
mkdir -p "$OUT" "$REP"
step() { echo "== $*" >&2; }

if [ ! -f "$OUT/physics-sim/physics.yml" ]; then
  step "fit-physics on a separate simulated run (150 throws, seed 9002)"
  "$BIN" simulate --config "$SCENARIO" --out "$OUT/physics-sim" --throws 150 --seed 9002 --quiet
  # the extracted points (outliers dropped): the raw positions log has the false detections
  "$BIN" extract-dataset --detections "$OUT/physics-sim/detections.csv" --stereo "$OUT/physics-sim/stereo.yml" \
    --out "$OUT/physics-sim/dataset.csv" --quiet
  python3 scripts/predict-points-to-log.py "$OUT/physics-sim/dataset.csv" "$OUT/physics-sim/points_log.csv" \
    "$OUT/physics-sim/flights.csv"
  "$BIN" fit-physics --positions "$OUT/physics-sim/points_log.csv" --throws "$OUT/physics-sim/flights.csv" \
    --out "$OUT/physics-sim/physics.yml" --report "$OUT/physics-sim" --quiet | head -1
fi
if [ ! -f "$OUT/sim/truth.csv" ]; then
  step "simulate 1000 throws, seed $SEED"
  "$BIN" simulate --config "$SCENARIO" --out "$OUT/sim" --throws 1000 --seed "$SEED" --quiet
fi
if [ ! -f "$OUT/dataset.csv" ]; then
  step "extract-dataset from the detections log with the true rig"
  "$BIN" extract-dataset --detections "$OUT/sim/detections.csv" --stereo "$OUT/sim/stereo.yml" \
    --out "$OUT/extracted.csv" --quiet
  python3 scripts/predict-truth-labels.py "$OUT/sim" "$OUT/extracted.csv" "$OUT/dataset.csv"
fi
step "fit-regressors (split seed 1, test fraction 0.23; spin-along-flight prior 0.03 /s, docs/predict.md)"
"$BIN" fit-regressors --dataset "$OUT/dataset.csv" --physics "$OUT/physics-sim/physics.yml" \
  --kw-prior-along-sd 0.03 --out "$OUT/regressors.yml" --report "$REP" --quiet
step "evaluate-dataset --truth: every predictor, the gross misses of the point-11 predictors (serves landing near the end line) and the x_hp error decomposition on the simulator's truth"
"$BIN" evaluate-dataset --dataset "$OUT/dataset.csv" --regressors "$OUT/regressors.yml" \
  --predictions "$OUT/predictions.csv" --report "$REP" --truth "$OUT/sim" --scenario "$SCENARIO" --quiet \
  | tee "$OUT/evaluate.txt"
