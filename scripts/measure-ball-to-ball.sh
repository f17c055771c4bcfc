#!/usr/bin/env bash
# Opt-in (not part of scripts/test.sh): the predictors on simulated throws whose constants
# vary ball to ball (configs/paper-scenario-varied.yml) beside the same chain with fixed
# constants (configs/paper-scenario.yml), against the simulator's exact crossings.
# Per scenario: simulate training throws (seed 1) -> extract-dataset -> fit-physics on the
# measured positions (no truth) -> fit-regressors with those constants; then fresh test
# throws (seed --seed, default 914: not used in development) -> extract-dataset ->
# evaluate-dataset --truth. Writes OUT/<scenario>/truth.md and prints its predictor table.
#
#   scripts/measure-ball-to-ball.sh [--train N] [--test N] [--seed S] [--scenario FILE]...
#
# Environment: BUILD (default build), OUT (default ${TMPDIR:-/tmp}/spinstrike-ball-to-ball),
# FIT_ARGS (extra fit-regressors options, e.g. "--bounce nakashima" for the baseline).
# CPU: ~3 min per scenario at the defaults (600 training, 300 test throws).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
OUT=${OUT:-${TMPDIR:-/tmp}/spinstrike-ball-to-ball}
BIN="$BUILD/apps/spinstrike/spinstrike"
train=600
test=300
seed=914
scenarios=()
while [ $# -gt 0 ]; do
  case "$1" in
    --train) train="$2"; shift 2 ;;
    --test) test="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --scenario) scenarios+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "measure-ball-to-ball.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ ${#scenarios[@]} -gt 0 ] || scenarios=(configs/paper-scenario.yml configs/paper-scenario-varied.yml)
[ -x "$BIN" ] || { echo "measure-ball-to-ball.sh: $BIN not built (scripts/build.sh)" >&2; exit 1; }
for sc in "${scenarios[@]}"; do
  [ -f "$sc" ] || { echo "measure-ball-to-ball.sh: $sc: file not found" >&2; exit 1; }
  name=$(basename "$sc" .yml)
  D="$OUT/$name"
  mkdir -p "$D"
  echo "== $name: $train training throws (seed 1), $test test throws (seed $seed)"
  "$BIN" simulate --config "$sc" --out "$D/train" --throws "$train" --seed 1 --quiet
  "$BIN" extract-dataset --positions "$D/train/positions.csv" --out "$D/train.csv" --quiet
  "$BIN" fit-physics --positions "$D/train/positions.csv" --out "$D/physics.yml" --report "$D/physics" --quiet
  "$BIN" fit-regressors --dataset "$D/train.csv" --physics "$D/physics.yml" --out "$D/regressors.yml" --quiet ${FIT_ARGS:-}
  "$BIN" simulate --config "$sc" --out "$D/test" --throws "$test" --seed "$seed" --quiet
  "$BIN" extract-dataset --positions "$D/test/positions.csv" --out "$D/test.csv" --quiet
  "$BIN" evaluate-dataset --dataset "$D/test.csv" --regressors "$D/regressors.yml" --predictions "$D/predictions.csv" \
    --report "$D/evaluation" --truth "$D/test" --scenario "$sc" | grep -E "^  (top|back) " || true
done
