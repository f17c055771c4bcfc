#!/usr/bin/env bash
# The main command: installs what is missing, builds, and runs the whole pipeline on
# simulated data with the built-in defaults:
#   simulate -> stereo-calibrate -> extract-dataset (-> tune-detector, and the detector on held-out
#   footage: reports/detector/) -> fit-physics -> fit-regressors
#   -> tune-fuzzy -> evaluate-dataset -> closed-loop strikes
# and on the bundled real launcher flights (data/real/lfg-launcher, reports/real-flights/):
#   fit-physics -> extract-dataset at 60 fps -> fit-regressors with those constants -> evaluate-dataset
# and on the same recordings' raw camera detections (three free-running cameras, reports/real-rig/):
#   import-rig -> extract-dataset --camera-detections (rig refined, tracks) -> fit-regressors -> evaluate-dataset
#   and the robot's own path on them: extract-dataset --camera-method causal (the runtime's
#   triangulation) -> fit-regressors -> evaluate-dataset, and replay of one recording
#   detection by detection (reports/real-rig/causal/)
# Data go to out/ (or $SPINSTRIKE_OUT), reports to reports/ (or $SPINSTRIKE_REPORTS).
# SPINSTRIKE_THROWS (training serves, default 600) and SPINSTRIKE_STRIKE_THROWS (closed-loop
# serves per run, default 300) make a short run of the same stages (.ci/run uses one).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BIN="${SPINSTRIKE_BUILD_DIR:-build}/apps/spinstrike/spinstrike"
OUT="${SPINSTRIKE_OUT:-out}"
REP="${SPINSTRIKE_REPORTS:-reports}"
THROWS="${SPINSTRIKE_THROWS:-600}"
STRIKE_THROWS="${SPINSTRIKE_STRIKE_THROWS:-300}"
mkdir -p "$OUT/params" "$REP"
step() { echo; echo "== $*"; }

step "simulate: the paper's scenario, $THROWS throws, 2 of them rendered as stereo video, 16 chessboard pairs"
"$BIN" simulate --config configs/paper-scenario.yml --out "$OUT/sim" --throws "$THROWS" --seed 1 \
  --render video --render-throws 2 --chessboards 16 --world-board --world-square-cm 8 --quiet
cp "$OUT/sim/summary.md" "$REP/simulation.md"

step "stereo-calibrate: the simulated rig from its rendered chessboards (world frame from the board on the table)"
"$BIN" stereo-calibrate --list "$OUT/sim/chessboards/stereo_calib.xml" --board-cols 9 --board-rows 6 --square-cm 4 \
  --world-left "$OUT/sim/chessboards/world_left.png" --world-right "$OUT/sim/chessboards/world_right.png" \
  --world-square-cm 8 --world-origin-cm=-32,50 --world-yaw-deg 0 --out "$OUT/params/stereo.yml" --report "$REP/calibration" --quiet

step "extract-dataset: the rendered stereo video (detector + triangulation with the calibration just computed)"
"$BIN" extract-dataset --left-video "$OUT/sim/left.avi" --right-video "$OUT/sim/right.avi" \
  --timestamps "$OUT/sim/frames.csv" --exposure-ms 4 --detector configs/detector.yml \
  --stereo "$OUT/params/stereo.yml" --out "$OUT/video-dataset.csv" --quiet

step "tune-detector: the detector's config learned from that video itself (no labels); extract-dataset again with it"
mkdir -p "$REP/detector"
"$BIN" tune-detector --left-video "$OUT/sim/left.avi" --right-video "$OUT/sim/right.avi" --timestamps "$OUT/sim/frames.csv" \
  --stereo "$OUT/params/stereo.yml" --out "$OUT/detector-tuned.yml" --report "$REP/detector/tune" --quiet
"$BIN" extract-dataset --left-video "$OUT/sim/left.avi" --right-video "$OUT/sim/right.avi" \
  --timestamps "$OUT/sim/frames.csv" --exposure-ms 4 --detector "$OUT/detector-tuned.yml" \
  --stereo "$OUT/params/stereo.yml" --out "$OUT/video-dataset-tuned.csv" --quiet

DETECTOR_SEEDS="${SPINSTRIKE_DETECTOR_SEEDS:-101 102 103}"
DETECTOR_THROWS="${SPINSTRIKE_DETECTOR_THROWS:-6}"
step "detector on footage it was not made for: held-out footage (seeds $DETECTOR_SEEDS; real flights on the real camera frames, renders with other balls), built-in settings against tune-detector"
scripts/detector-footage.sh --build "${SPINSTRIKE_BUILD_DIR:-build}" --out "$OUT/detector-footage" --set held-out \
  --seeds "$DETECTOR_SEEDS" --throws "$DETECTOR_THROWS" --compare
cp "$OUT/detector-footage/README.md" "$REP/detector/footage.md"

step "extract-dataset: the whole detections log with the same calibration"
"$BIN" extract-dataset --detections "$OUT/sim/detections.csv" --stereo "$OUT/params/stereo.yml" \
  --out "$OUT/dataset.csv" --report "$REP/extraction" --quiet

step "fit-physics: k_D, k_M, e, mu from the 88 real MPI launcher flights"
"$BIN" fit-physics --positions data/real/mpi-launcher/positions.csv --throws data/real/mpi-launcher/throws.csv \
  --out "$OUT/physics-real.yml" --report "$REP/physics-real" --quiet

REAL="$OUT/real-flights"
REAL_REP="$REP/real-flights"
mkdir -p "$REAL" "$REAL_REP"
step "real flights: fit-physics on the 365 recorded lfg launcher flights (every bounce, served balls included; per-flight constants)"
"$BIN" fit-physics --positions data/real/lfg-launcher/positions.csv --throws data/real/lfg-launcher/throws.csv \
  --out "$REAL/physics.yml" --report "$REAL_REP/physics" --quiet
step "real flights: extract-dataset at the paper's 60 fps, hitting plane 20 cm inside the end line"
"$BIN" extract-dataset --positions data/real/lfg-launcher/positions.csv --frame-rate 60 --y-hp 20 \
  --out "$REAL/dataset.csv" --report "$REAL_REP/extraction" --quiet
step "real flights: fit-regressors with the constants fit-physics just fitted on them, train/test split"
"$BIN" fit-regressors --dataset "$REAL/dataset.csv" --physics "$REAL/physics.yml" --y-hp 20 --min-throws 20 \
  --out "$REAL/regressors.yml" --report "$REAL_REP/fit" --quiet
step "real flights: evaluate-dataset (every predictor, per spin class)"
"$BIN" evaluate-dataset --dataset "$REAL/dataset.csv" --regressors "$REAL/regressors.yml" --robot configs/robot-real-flights.yml \
  --predictions "$REAL/predictions.csv" --report "$REAL_REP/evaluation" --quiet

RIG="$OUT/real-rig"
RIG_REP="$REP/real-rig"
mkdir -p "$RIG" "$RIG_REP"
LFG=data/real/lfg-launcher
step "real rig: import-rig, the three lfg cameras' published calibrations (ROS-style YAML) into the table frame"
"$BIN" import-rig --camera 22276213=$LFG/cameras/22276213_calibration.yaml \
  --camera 22276209=$LFG/cameras/22276209_calibration.yaml --camera 22276216=$LFG/cameras/22276216_calibration.yaml \
  --world-from-source="-1 0 0 0 -1 0 0 0 1 39.6 36.6 0" --source-unit m --out "$RIG/rig.yml" --quiet
step "real rig: extract-dataset from the three free-running cameras' detections (rig refined on 6 recordings, continuous-time tracks; 60 fps, plane 20 cm inside the end line)"
"$BIN" extract-dataset --camera-detections $LFG/camera-detections --rig "$RIG/rig.yml" --refine-rig --refine-logs 6 \
  --rig-out "$RIG/rig-refined.yml" --positions-out "$RIG/positions.csv" --frame-rate 60 --y-hp 20 \
  --out "$RIG/dataset.csv" --report "$RIG_REP/extraction" --quiet
step "real rig: fit-regressors and evaluate-dataset on the dataset from our own tracks (constants from fit-physics on the flights)"
"$BIN" fit-regressors --dataset "$RIG/dataset.csv" --physics "$REAL/physics.yml" --y-hp 20 --min-throws 20 \
  --out "$RIG/regressors.yml" --report "$RIG_REP/fit" --quiet
"$BIN" evaluate-dataset --dataset "$RIG/dataset.csv" --regressors "$RIG/regressors.yml" --robot configs/robot-real-flights.yml \
  --predictions "$RIG/predictions.csv" --report "$RIG_REP/evaluation" --quiet
step "real rig, the robot's path: extract-dataset --camera-method causal (the runtime's causal triangulation, refined rig), fit-regressors, evaluate-dataset; replay of one recording"
CAUSAL="$RIG/causal"
mkdir -p "$CAUSAL/params" "$RIG_REP/causal"
"$BIN" extract-dataset --camera-detections $LFG/camera-detections --rig "$RIG/rig-refined.yml" --camera-method causal \
  --y-hp 20 --positions-out "$CAUSAL/positions.csv" --out "$CAUSAL/dataset.csv" --report "$RIG_REP/causal/extraction" --quiet
"$BIN" fit-regressors --dataset "$CAUSAL/dataset.csv" --physics "$REAL/physics.yml" --y-hp 20 --min-throws 20 \
  --out "$CAUSAL/params/regressors.yml" --report "$RIG_REP/causal/fit" --quiet
"$BIN" evaluate-dataset --dataset "$CAUSAL/dataset.csv" --regressors "$CAUSAL/params/regressors.yml" \
  --robot configs/robot-real-flights.yml --predictions "$CAUSAL/predictions.csv" --report "$RIG_REP/causal/evaluation" --quiet
cp configs/fuzzy-default.yml "$CAUSAL/params/fuzzy.yml"
cp configs/robot-real-flights.yml "$CAUSAL/params/robot.yml"
cp "$RIG/rig-refined.yml" "$CAUSAL/params/rig.yml"
"$BIN" replay --camera-detections $LFG/camera-detections/n1_n1.csv --params "$CAUSAL/params" --out "$CAUSAL/replay-n1_n1.csv"

step "fit-regressors: the paper's Eq. 6-8 per spin class, physics and hybrid predictors"
"$BIN" fit-regressors --dataset "$OUT/dataset.csv" --out "$OUT/params/regressors.yml" --report "$REP/fit" --quiet

step "tune-fuzzy: membership sets against the middles of the success windows of tilt (controller inputs predicted: refined; and paper for the paper-faithful loop)"
cp configs/robot.yml "$OUT/params/robot.yml"
cp configs/strike.yml "$OUT/params/strike.yml"
"$BIN" tune-fuzzy --dataset "$OUT/dataset.csv" --regressors "$OUT/params/regressors.yml" --truth "$OUT/sim/truth.csv" --scenario configs/paper-scenario.yml \
  --robot "$OUT/params/robot.yml" --strike "$OUT/params/strike.yml" --predictor refined \
  --out "$OUT/params/fuzzy.yml" --report "$REP/tune" --quiet
# Parameter folders of the other closed loops: the default sets, and sets tuned on the paper predictor's z_hp.
for dir in params-default params-paper; do
  mkdir -p "$OUT/$dir"
  cp "$OUT/params/robot.yml" "$OUT/params/strike.yml" "$OUT/params/regressors.yml" "$OUT/$dir/"
done
cp configs/fuzzy-default.yml "$OUT/params-default/fuzzy.yml"
"$BIN" tune-fuzzy --dataset "$OUT/dataset.csv" --regressors "$OUT/params/regressors.yml" --truth "$OUT/sim/truth.csv" --scenario configs/paper-scenario.yml \
  --robot "$OUT/params/robot.yml" --strike "$OUT/params/strike.yml" --predictor paper \
  --out "$OUT/params-paper/fuzzy.yml" --report "$REP/tune/paper" --quiet

step "evaluate-dataset: errors of every predictor next to the paper's Tables 3-4; with --truth the measured labels, spin classes and predictors against the simulator's exact crossings (truth.md)"
"$BIN" evaluate-dataset --dataset "$OUT/dataset.csv" --regressors "$OUT/params/regressors.yml" \
  --fuzzy "$OUT/params/fuzzy.yml" --predictions "$OUT/predictions.csv" --report "$REP/evaluation" \
  --truth "$OUT/sim" --scenario configs/paper-scenario.yml --quiet

STRIKE_SEED="${SPINSTRIKE_STRIKE_SEED:-5}"
step "simulate --strike: the closed loop on fresh throws (seed $STRIKE_SEED), the paper's Table 5 analogue: paper-faithful and refined prediction, default and tuned sets"
{
  echo "# Closed-loop strikes (Table 5 analogue)"
  echo
  echo "$STRIKE_THROWS fresh throws of the paper scenario (seed $STRIKE_SEED), four closed loops on the same throws:"
  echo "paper-faithful prediction (\`--predictor paper\`, Eq. 6-8 refitted) and the best predictor"
  echo "(\`--predictor refined\`), each with the default sets (configs/fuzzy-default.yml) and with the sets"
  echo "tune-fuzzy fitted on that predictor's z_hp (\`$OUT/params-paper\`, \`$OUT/params\`)."
} > "$REP/strikes.md"
for run in "paper default params-default" "paper tuned params-paper" "refined default params-default" "refined tuned params"; do
  set -- $run
  "$BIN" simulate --config configs/paper-scenario.yml --out "$OUT/strike-$1-$2" --throws "$STRIKE_THROWS" --seed "$STRIKE_SEED" \
    --params "$OUT/$3" --strike --predictor "$1" --quiet
  { echo; echo "## $1 predictor, $2 sets"; sed -e '1,/^# /{/^# /d}' "$OUT/strike-$1-$2/strikes.md"; } >> "$REP/strikes.md"
done

# Success rates of a strikes.csv: "top back" in percent (columns found by header name).
rates() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
           { n[$col["spin"]]++; ok[$col["spin"]] += $col["success"] }
           END { printf "%.1f %.1f", n["top"] ? 100 * ok["top"] / n["top"] : -1, n["back"] ? 100 * ok["back"] / n["back"] : -1 }' "$1"
}
# Mean and worst of "top back top back ..." rates, printed with $2 (mean top, back, worst top, back).
mean_worst() {
  echo "$1" | awk -v fmt="$2" '{ for (i = 1; i <= NF; i += 2) { t += $i; b += $(i + 1); k++;
      if (k == 1 || $i < wt) wt = $i; if (k == 1 || $(i + 1) < wb) wb = $(i + 1) } printf fmt, t / k, b / k, wt, wb }'
}

STRIKE_SEEDS="${SPINSTRIKE_STRIKE_SEEDS:-5 6 7 8 9}"
step "Table 5 over seeds: the four closed loops on $STRIKE_THROWS fresh throws of each seed ($STRIKE_SEEDS)"
{
  echo
  echo "## Table 5 over seeds"
  echo
  echo "The same four closed loops on $STRIKE_THROWS fresh throws of each closed-loop seed (the parameter"
  echo "folders above, trained on seed 1), and the hybrid and physics predictors with the refined predictor's tuned"
  echo "sets: success in % (topspin / backspin) per seed, their mean and the worst seed."
  echo
  printf "| predictor, sets |"; for seed in $STRIKE_SEEDS; do printf " seed %s |" "$seed"; done; echo " mean | worst |"
  printf "|---|"; for seed in $STRIKE_SEEDS; do printf -- "---|"; done; echo "---|---|"
} >> "$REP/strikes.md"
for run in "paper default params-default" "paper tuned params-paper" "refined default params-default" "refined tuned params" \
           "hybrid tuned params" "physics tuned params"; do
  set -- $run
  row="| $1, $2 |"; all=""
  if [ "$1" = hybrid ] || [ "$1" = physics ]; then row="| $1, tuned (refined's sets) |"; fi
  for seed in $STRIKE_SEEDS; do
    dir="$OUT/strike-$1-$2"
    if [ "$seed" != "$STRIKE_SEED" ] || [ ! -f "$dir/strikes.csv" ]; then
      dir="$OUT/strike-seeds/$1-$2-$seed"
      "$BIN" simulate --config configs/paper-scenario.yml --out "$dir" --throws "$STRIKE_THROWS" --seed "$seed" \
        --params "$OUT/$3" --strike --predictor "$1" --quiet > /dev/null
    fi
    r=$(rates "$dir/strikes.csv"); all="$all $r"
    row="$row $(echo "$r" | awk '{ printf "%.1f / %.1f", $1, $2 }') |"
  done
  row="$row $(mean_worst "$all" "%.1f / %.1f | %.1f / %.1f |")"
  echo "$row" >> "$REP/strikes.md"
done

STRIKE_LATENCIES="${SPINSTRIKE_STRIKE_LATENCIES:-0 10 20 30 40 60 100 150}"
step "success against latency: the tuned closed loops (seed $STRIKE_SEED) with robot.yml's latency set to $STRIKE_LATENCIES ms"
{
  echo
  echo "## Success against latency"
  echo
  echo "The tuned closed loops (seed $STRIKE_SEED, $STRIKE_THROWS throws) with robot.yml's \`swing.latency_ms\` (exposure to"
  echo "motor command; shipped 20 ms, docs/kinematics.md \"Latency\") set to each value; the sets stay those tuned at 20 ms."
  echo "Success in % (topspin / backspin):"
  echo
  printf "| predictor |"; for l in $STRIKE_LATENCIES; do printf " %s ms |" "$l"; done; echo
  printf "|---|"; for l in $STRIKE_LATENCIES; do printf -- "---|"; done; echo
} >> "$REP/strikes.md"
for run in "paper params-paper" "refined params"; do
  set -- $run
  row="| $1 |"
  for l in $STRIKE_LATENCIES; do
    dir="$OUT/strike-latency/$1-$l"
    mkdir -p "$dir/params"
    cp "$OUT/$2/"*.yml "$dir/params/"
    sed -i -e "s/^  latency_ms: [0-9.]*/  latency_ms: $l/" "$dir/params/robot.yml"
    "$BIN" simulate --config configs/paper-scenario.yml --out "$dir" --throws "$STRIKE_THROWS" --seed "$STRIKE_SEED" \
      --params "$dir/params" --strike --predictor "$1" --quiet > /dev/null
    row="$row $(rates "$dir/strikes.csv" | awk '{ printf "%.1f / %.1f", $1, $2 }') |"
  done
  echo "$row" >> "$REP/strikes.md"
done

PRACTICE_SEEDS="${SPINSTRIKE_PRACTICE_SEEDS:-1 2 3 4 5}"
PRACTICE_ROUNDS="${SPINSTRIKE_PRACTICE_ROUNDS:-4}"
PRACTICE_THROWS="${SPINSTRIKE_PRACTICE_THROWS:-150}"
step "practice: from the default sets, $PRACTICE_ROUNDS rounds of $PRACTICE_THROWS serves learned from strike outcomes only (training seeds $PRACTICE_SEEDS; paper and refined, in parallel)"
# Training seed k: practice serves 1000 k + 1 .. 1000 k + rounds; judged after every round on
# the closed-loop seed 4 + k (the Table 5 seeds 5.. above, so truth-tuned and learned sets
# meet the same serves).
practise() {
  for k in $PRACTICE_SEEDS; do
    "$BIN" simulate --config configs/paper-scenario.yml --out "$OUT/practice/$1-$k" --params "$OUT/params-default" \
      --strike --predictor "$1" --practice-rounds "$PRACTICE_ROUNDS" --throws "$PRACTICE_THROWS" --seed $((1000 * k)) \
      --eval-throws "$STRIKE_THROWS" --eval-seed $((4 + k)) --quiet > /dev/null
    mkdir -p "$REP/practice/$1-$k"
    cp "$OUT/practice/$1-$k/practice.md" "$OUT/practice/$1-$k/practice.png" "$REP/practice/$1-$k/"
  done
}
rm -rf "$OUT/practice" "$REP/practice"
practise paper & paper_job=$!
practise refined
wait "$paper_job"
{
  echo
  echo "## Learning the sets from strike outcomes (practice rounds)"
  echo
  echo "From the default sets (configs/fuzzy-default.yml), \`simulate --strike --practice-rounds $PRACTICE_ROUNDS\` with"
  echo "$PRACTICE_THROWS serves per round, 20 ms latency (robot.yml): every round strikes, logs strikes.csv and learns the sets from"
  echo "the logged outcomes alone (\`tune-fuzzy --strikes\`: no truth, no simulator; docs/strike-learning.md). After each round"
  echo "the learned sets are judged on $STRIKE_THROWS fresh serves of closed-loop seed 4 + k for training seed k. Success in %"
  echo "(topspin / backspin): mean over the training seeds ($PRACTICE_SEEDS) and the worst; per-run reports and plots in"
  echo "[practice/](practice/) (e.g. [refined, seed ${PRACTICE_SEEDS%% *}](practice/refined-${PRACTICE_SEEDS%% *}/practice.md))."
  echo
  printf "| predictor | start sets |"; for r in $(seq 1 "$PRACTICE_ROUNDS"); do printf " after round %s |" "$r"; done; echo
  printf "|---|---|"; for r in $(seq 1 "$PRACTICE_ROUNDS"); do printf -- "---|"; done; echo
} >> "$REP/strikes.md"
# mean / worst over the training seeds of one round's judgement ("" = the start sets).
round_rates() {
  all=""
  for k in $PRACTICE_SEEDS; do
    if [ "$2" = 0 ]; then f="$OUT/practice/$1-$k/start/strikes.csv"; else f="$OUT/practice/$1-$k/round-$2/eval/strikes.csv"; fi
    all="$all $(rates "$f")"
  done
  mean_worst "$all" "%.1f / %.1f (worst %.1f / %.1f)"
}
for p in paper refined; do
  row="| $p | $(round_rates "$p" 0) |"
  for r in $(seq 1 "$PRACTICE_ROUNDS"); do row="$row $(round_rates "$p" "$r") |"; done
  echo "$row" >> "$REP/strikes.md"
done
{
  echo
  echo "Both tunings side by side, on the same serves (closed-loop seeds 4 + k): the sets fitted to the truth's success"
  echo "windows (tune-fuzzy --truth, trained on seed 1; the table over seeds above) and the sets learned from strike outcomes"
  echo "after round $PRACTICE_ROUNDS (training seed k). Success in % (topspin / backspin):"
  echo
  printf "| predictor, tuning |"; for k in $PRACTICE_SEEDS; do printf " seed %s |" "$((4 + k))"; done; echo " mean | worst |"
  printf "|---|"; for k in $PRACTICE_SEEDS; do printf -- "---|"; done; echo "---|---|"
} >> "$REP/strikes.md"
for run in "paper truth params-paper" "paper outcomes -" "refined truth params" "refined outcomes -"; do
  set -- $run
  row="| $1, $2 |"; all=""
  for k in $PRACTICE_SEEDS; do
    seed=$((4 + k))
    if [ "$2" = outcomes ]; then
      f="$OUT/practice/$1-$k/round-$PRACTICE_ROUNDS/eval/strikes.csv"
    else
      dir="$OUT/strike-seeds/$1-tuned-$seed"
      [ "$seed" = "$STRIKE_SEED" ] && dir="$OUT/strike-$1-tuned"
      if [ ! -f "$dir/strikes.csv" ]; then
        "$BIN" simulate --config configs/paper-scenario.yml --out "$dir" --throws "$STRIKE_THROWS" --seed "$seed" \
          --params "$OUT/$3" --strike --predictor "$1" --quiet > /dev/null
      fi
      f="$dir/strikes.csv"
    fi
    r=$(rates "$f"); all="$all $r"
    row="$row $(echo "$r" | awk '{ printf "%.1f / %.1f", $1, $2 }') |"
  done
  row="$row $(mean_worst "$all" "%.1f / %.1f | %.1f / %.1f |")"
  echo "$row" >> "$REP/strikes.md"
done

echo
echo "pipeline done: data in $OUT/, parameter files in $OUT/params/, reports in $REP/"
