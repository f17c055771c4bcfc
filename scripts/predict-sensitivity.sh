#!/usr/bin/env bash
# Sensitivity of issue 5's evidence to the scenario's spin rates (docs/predict.md
# "Sensitivity"): configs/paper-scenario.yml with the two spin-rate means replaced by the
# real MPI launcher's fitted ones (top 25, back 34 rev/s; reports/predict/fit-physics-real.md),
# run through the same scripts/predict-evidence.sh (same seeds). Writes OUT/scenario.yml and
# the reports to OUT/reports (not reports/: the committed evidence stays the default run).
#   scripts/predict-sensitivity.sh [OUT (default out/predict-sensitivity)] [TOP_REV_S] [BACK_REV_S] [SEED]
# SEED (default 20261216, the evidence run's) draws the 1000 evaluated throws.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-out/predict-sensitivity}"
TOP="${2:-25}"
BACK="${3:-34}"
SEED="${4:-20261216}"
mkdir -p "$OUT"
sed -e "/spin: top/,/spin: back/ s/spin_rev_s: { dist: normal, mean: [0-9.]*,/spin_rev_s: { dist: normal, mean: $TOP,/" \
    -e "/spin: back/,\$ s/spin_rev_s: { dist: normal, mean: [0-9.]*,/spin_rev_s: { dist: normal, mean: $BACK,/" \
    configs/paper-scenario.yml > "$OUT/scenario.yml"
grep -q "mean: $TOP," "$OUT/scenario.yml" && grep -q "mean: $BACK," "$OUT/scenario.yml" ||
  { echo "predict-sensitivity.sh: could not set the spin rates in $OUT/scenario.yml" >&2; exit 1; }
SCENARIO="$OUT/scenario.yml" REPORT_DIR="$OUT/reports" scripts/predict-evidence.sh "$OUT/run" "$SEED"
