#!/usr/bin/env bash
# The ball detector on footage it was not made for (issue of that name): generates the test
# footage (bench/footage_testset: kind real = lfg flights composited onto the real camera
# frames, kind render = the project's renderer with other balls and lights), runs
# `spinstrike extract-dataset` on the video and on the footage's truth, scores the detections
# (bench/footage_score) and writes every table into OUT/README.md.
#
#   scripts/detector-footage.sh [--build DIR] [--out DIR] [--set dev|held-out] [--detector yml] [--tune]
#                               [--throws N] [--keep]
#
#   --build DIR     build tree (default build): apps/spinstrike/spinstrike, bench/footage_testset, bench/footage_score
#   --out DIR       output folder (default out/detector-footage): DIR/<set>/<kind>-seed<S>/ per footage, DIR/README.md
#   --set           dev: seeds 1-2 (tune and look at these); held-out: seeds 101-103 (only to measure)
#   --detector yml  detector config for extract-dataset (default: its built-in settings)
#   --tune          first `spinstrike tune-detector` on each footage itself, then extract with the tuned config
#                   (skipped, with a note, when the command does not exist)
#   --throws N      throws per footage (default 6)
#   --keep          reuse footage already generated in OUT (same arguments give the same bytes)
#
# Real footage is extracted with --y-hp 20 (the lfg flights' hitting plane, as run-pipeline.sh),
# render footage with the default plane. timestamps.csv is at mid-exposure: no --exposure-ms.
# A failed extraction (e.g. no throw kept) is recorded in the README instead of stopping the
# run; its detections are then made by footage_score --video (extract-dataset's own video
# path), since extract-dataset writes --detections-out only when it keeps a throw. Takes ~1-2 min per footage of 6 throws.
set -euo pipefail

usage() { sed -n '8,9p' "$0" | sed 's/^# *//' >&2; }
ARGS="$*"
BUILD=build
OUT=out/detector-footage
SET=dev
DETECTOR=""
TUNE=0
THROWS=6
KEEP=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) BUILD="${2:?--build: expected a folder}"; shift 2 ;;
    --out) OUT="${2:?--out: expected a folder}"; shift 2 ;;
    --set) SET="${2:?--set: expected dev or held-out}"; shift 2 ;;
    --detector) DETECTOR="${2:?--detector: expected a file}"; shift 2 ;;
    --tune) TUNE=1; shift ;;
    --throws) THROWS="${2:?--throws: expected a number}"; shift 2 ;;
    --keep) KEEP=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "detector-footage.sh: unknown argument '$1'" >&2; usage; exit 2 ;;
  esac
done
case "$SET" in
  dev) SEEDS="1 2" ;;
  held-out) SEEDS="101 102 103" ;;
  *) echo "detector-footage.sh: --set: expected dev or held-out, got '$SET'" >&2; exit 2 ;;
esac
[[ "$THROWS" =~ ^[1-9][0-9]*$ ]] || { echo "detector-footage.sh: --throws: expected a positive integer" >&2; exit 2; }
[[ -z "$DETECTOR" || -f "$DETECTOR" ]] || { echo "detector-footage.sh: $DETECTOR: no such file" >&2; exit 1; }
BIN="$BUILD/apps/spinstrike/spinstrike"
GEN="$BUILD/bench/footage_testset"
SCORE="$BUILD/bench/footage_score"
for exe in "$BIN" "$GEN" "$SCORE"; do
  [[ -x "$exe" ]] || { echo "detector-footage.sh: $exe: not built (cmake --build $BUILD --target $(basename "$exe"))" >&2; exit 1; }
done

step() { echo "== $*" >&2; }
# Seconds since the epoch, for the timings.
now() { date +%s; }
# The last line of a log that says something (extract-dataset's one-line error).
last_line() { grep -v '^[[:space:]]*$' "$1" | tail -n 1 | cut -c1-300; }

TUNE_NOTE=""
if [[ $TUNE == 1 ]]; then
  if ! "$BIN" tune-detector --help >/dev/null 2>&1; then
    TUNE_NOTE="--tune asked for, but \`spinstrike tune-detector --help\` fails in this build: tuning skipped."
    echo "detector-footage.sh: $TUNE_NOTE" >&2
    TUNE=0
  fi
fi
if [[ $TUNE == 1 ]]; then DETECTOR_TEXT="tuned per footage by \`spinstrike tune-detector\` on that footage"
elif [[ -n "$DETECTOR" ]]; then DETECTOR_TEXT="\`$DETECTOR\`"
else DETECTOR_TEXT="extract-dataset's built-in settings (no --detector)"; fi

mkdir -p "$OUT/$SET"
BODY="$OUT/$SET/.body.md"
: > "$BODY"
START=$(now)
for seed in $SEEDS; do
  for kind in real render; do
    D="$OUT/$SET/$kind-seed$seed"
    TITLE="$kind, seed $seed ($SET)"
    YHP=()
    if [[ $kind == real ]]; then YHP=(--y-hp 20); fi
    T0=$(now)
    if [[ $KEEP == 1 && -f "$D/truth.csv" ]]; then
      step "$TITLE: footage kept from $D"
    else
      step "$TITLE: footage_testset"
      rm -rf "$D"
      mkdir -p "$D"
      if ! "$GEN" --kind "$kind" --seed "$seed" --throws "$THROWS" --out "$D" 2> "$D.generate.log"; then
        echo "detector-footage.sh: footage_testset failed: $(last_line "$D.generate.log")" >&2
        exit 1
      fi
    fi
    T1=$(now)
    NOTES=()
    # The truth's dataset: what a perfect detector would give.
    if ! "$BIN" extract-dataset --detections "$D/truth-detections.csv" --stereo "$D/stereo.yml" "${YHP[@]}" \
        --out "$D/truth-dataset.csv" --quiet > "$D/truth-extract.log" 2>&1; then
      NOTES+=("extract-dataset on the truth failed: $(last_line "$D/truth-extract.log")")
      rm -f "$D/truth-dataset.csv"
    fi
    DET=()
    if [[ $TUNE == 1 ]]; then
      step "$TITLE: tune-detector"
      if "$BIN" tune-detector --left-video "$D/left" --right-video "$D/right" --timestamps "$D/timestamps.csv" \
          --stereo "$D/stereo.yml" --out "$D/detector.yml" --report "$D/tune" > "$D/tune.log" 2>&1; then
        DET=(--detector "$D/detector.yml")
      else
        NOTES+=("tune-detector failed ($(last_line "$D/tune.log")): extracted with ${DETECTOR:-the built-in settings}")
        if [[ -n "$DETECTOR" ]]; then DET=(--detector "$DETECTOR"); fi
      fi
    elif [[ -n "$DETECTOR" ]]; then
      DET=(--detector "$DETECTOR")
    fi
    T2=$(now)
    step "$TITLE: extract-dataset on the video"
    rm -f "$D/dataset.csv" "$D/detections.csv"
    EXTRACTED=1
    if ! "$BIN" extract-dataset --left-video "$D/left" --right-video "$D/right" --timestamps "$D/timestamps.csv" \
        --stereo "$D/stereo.yml" "${DET[@]}" "${YHP[@]}" --out "$D/dataset.csv" --detections-out "$D/detections.csv" \
        --quiet > "$D/extract.log" 2>&1; then
      EXTRACTED=0
      NOTES+=("extract-dataset on the video failed: $(last_line "$D/extract.log")")
    fi
    T3=$(now)
    {
      echo "### $TITLE"
      echo
      echo "Footage \`$D\` ($(grep -m1 '^- ' "$D/README.md" | sed 's/^- //')). Times: footage $((T1 - T0)) s, tuning $((T2 - T1)) s, extraction $((T3 - T2)) s."
      echo
      for n in "${NOTES[@]}"; do echo "- **$n**"; done
      if [[ ${#NOTES[@]} -gt 0 ]]; then echo; fi
      DS=()
      if [[ -f "$D/truth-dataset.csv" ]]; then
        if [[ -f "$D/dataset.csv" ]]; then DS=(--truth-dataset "$D/truth-dataset.csv" --dataset "$D/dataset.csv")
        elif [[ $EXTRACTED == 0 ]]; then DS=(--truth-dataset "$D/truth-dataset.csv" --dataset none); fi
      fi
      VIDEO=()
      if [[ $EXTRACTED == 0 ]]; then
        # extract-dataset writes --detections-out only when it keeps a throw: the same video
        # path (OpenStereoVideo) run by footage_score gives the detections to score.
        echo "Detections from \`footage_score --video\` (extract-dataset's own video path; it writes \`--detections-out\` only when it keeps a throw)."
        echo
        VIDEO=(--video "$D" "${DET[@]}")
      fi
      if ! "$SCORE" --truth "$D/truth.csv" --detections "$D/detections.csv" "${DS[@]}" "${VIDEO[@]}" --title "Detections" \
          2> "$D/score.log"; then
        echo "**footage_score failed: $(last_line "$D/score.log")**"
      fi
      echo
    } >> "$BODY"
  done
done
TOTAL=$(( $(now) - START ))

{
  echo "# The ball detector on footage it was not made for ($SET set)"
  echo
  echo "Made by \`scripts/detector-footage.sh $ARGS\` (throws per footage: $THROWS; seeds $SEEDS; both kinds) in $TOTAL s."
  echo "Detector: $DETECTOR_TEXT."
  if [[ -n "$TUNE_NOTE" ]]; then echo; echo "**$TUNE_NOTE**"; fi
  echo
  echo "- **real**: lfg flights (data/real/lfg-launcher) seen by the real cameras 22276213 / 22276209 through their"
  echo "  published calibrations and composited onto their real frames (clutter, a red table edge, real noise),"
  echo "  radii scaled to 4-12 px per throw, uneven light; extracted with \`--y-hp 20\`."
  echo "- **render**: the project's renderer on simulated serves with other balls, lights, ambient, noise and exposures."
  echo "- Both: orange-family and white balls alternating per throw, exposure 1-6 ms, noise sd 1-4, JPEG quality 85 (4:2:0),"
  echo "  10-20 ball-free frames between throws. bench/footage_testset.cpp defines the footage and its truth,"
  echo "  bench/footage_score.cpp the figures: per camera image with the ball fully visible (disc and blur streak"
  echo "  inside the frame), found / within 1 px of the true mid-exposure centre / median and p90 centre error;"
  echo "  false detections over ball-free images; throws kept from the video against those kept from the truth."
  echo
  cat "$BODY"
} > "$OUT/README.md.tmp"
mv "$OUT/README.md.tmp" "$OUT/README.md"
rm -f "$BODY"
echo "wrote: $OUT/README.md" >&2
