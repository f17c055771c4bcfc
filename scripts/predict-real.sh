#!/usr/bin/env bash
# Issue 5's table on the real MPI launcher flights (docs/predict.md "Real flights"):
# extract-dataset at a hitting plane inside the recorded span (after the bounce), then
# evaluate-dataset; the table by scripts/predict-real-table.py. At 60 Hz (every 3rd sample,
# like the paper's cameras) and at the native ~180 Hz.
#   scripts/predict-real.sh [OUT (default out/predict-real)] [Y_HP_CM (default 10)]
# Physics constants: fit-physics on the same real flights (4 global constants from 87
# flights; reused from OUT/physics-real.yml when present).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SPINSTRIKE_BUILD_DIR:-build}/apps/spinstrike/spinstrike"
OUT="${1:-out/predict-real}"
YHP="${2:-10}"
REAL=data/real/mpi-launcher
REP=reports/predict-real
mkdir -p "$OUT" "$REP"
step() { echo "== $*" >&2; }

if [ ! -f "$OUT/physics-real.yml" ] || [ ! -f "$OUT/physics-report/fit-physics.md" ]; then
  step "fit-physics on the real flights (with the spin-axis bootstrap, 50 draws)"
  "$BIN" fit-physics --positions "$REAL/positions.csv" --throws "$REAL/throws.csv" --out "$OUT/physics-real.yml" \
    --report "$OUT/physics-report" --axis-noise 50 --quiet
fi
# The constants and the spin axes per flight class (the simulator's jitter, docs/simulator.md).
sed -e 's/(written as spins.csv)//' -e 's/Per flight: spins.csv/Per flight: spins-real.csv/' \
  "$OUT/physics-report/fit-physics.md" > reports/predict/fit-physics-real.md
cp "$OUT/physics-report/spins.csv" reports/predict/spins-real.csv
# The training-free predictors (physics, refined; the paper's Eq. 9-12 verbatim as a reference):
# configs/paper-regressors.yml with this plane and the real physics constants. The trained
# ones (paper refit, hybrid) need >= 8 throws of BOTH spin classes reaching the plane; the
# recordings end at or just after the bounce, so at most 5 backspin throws do (extract.txt).
{
  sed -e "s/^y_hp_cm: .*/y_hp_cm: $YHP/" -e "s/^primary: .*/primary: physics/" \
      -e "s/^description: .*/description: \"Eq. 9-12 verbatim with the real MPI physics constants (scripts\/predict-real.sh)\"/" \
      configs/paper-regressors.yml
  awk '/^physics:/ { on = 1 } /^uncertainty:/ { on = 0 } on' "$OUT/physics-real.yml"
} > "$OUT/regressors-physics-iso.yml"
# The physics estimator's spin prior from the launcher's measured spin-axis scatter
# (reports/predict/fit-physics-real.md: gyro 2.6 / 0.8 deg, sidespin 5.1 / 2.5 deg of
# |w| 156 / 214 rad/s, k_M 0.0022: k_M w sd ~0.01-0.03 /s): 0.03 /s along the flight and vertical.
{
  cat "$OUT/regressors-physics-iso.yml"
  printf 'estimator:\n   position_sd_cm: 0.3\n   kw_prior_sd_per_s: 0.5\n   kw_prior_along_sd_per_s: 0.03\n'
  printf '   kw_prior_vertical_sd_per_s: 0.03\n   max_iterations: 8\n   step_ms: 4\n'
} > "$OUT/regressors-physics.yml"
awk -F, 'NR == 1 { print; next } (NR - 2) % 3 == 0' "$REAL/positions.csv" > "$OUT/positions_60hz.csv"
for rate in 60 180; do
  pos="$REAL/positions.csv"
  [ "$rate" = 60 ] && pos="$OUT/positions_60hz.csv"
  d="$OUT/$rate"
  mkdir -p "$d"
  step "$rate Hz: extract-dataset --y-hp $YHP, evaluate-dataset"
  "$BIN" extract-dataset --positions "$pos" --y-hp "$YHP" --out "$d/extracted.csv" --quiet | head -1 | tee "$d/extract.txt"
  python3 scripts/predict-real-table.py label "$d/extracted.csv" "$d/dataset.csv" "$REAL/throws.csv" | tee -a "$d/extract.txt"
  "$BIN" evaluate-dataset --dataset "$d/dataset.csv" --regressors "$OUT/regressors-physics.yml" \
    --predictions "$d/predictions.csv" --report "$REP/$rate" --quiet > "$d/evaluate.txt"
  "$BIN" evaluate-dataset --dataset "$d/dataset.csv" --regressors "$OUT/regressors-physics-iso.yml" \
    --predictions "$d/predictions_iso.csv" --quiet > /dev/null
done
step "table"
python3 scripts/predict-real-table.py table "$OUT" "$YHP" | tee "$REP/README.md"
