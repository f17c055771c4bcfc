#!/usr/bin/env bash
# The ball detector on footage it was not made for (issue of that name): generates the test
# footage (bench/footage_testset: kind real = lfg flights composited onto the real camera
# frames, kind render = the project's renderer with other balls and lights), runs
# `spinstrike extract-dataset` on the video and on the footage's truth, scores the detections
# (bench/footage_score) and writes every table into OUT/README.md.
#
#   scripts/detector-footage.sh [--build DIR] [--out DIR] [--set dev|held-out] [--seeds "S1 S2 ..."]
#                               [--detector yml] [--tune | --compare] [--throws N] [--keep] [-h|--help]
#
#   --build DIR     build tree (default build): apps/spinstrike/spinstrike, bench/footage_testset, bench/footage_score
#   --out DIR       output folder (default out/detector-footage): DIR/<set>/<kind>-seed<S>/ per footage, DIR/README.md
#   --set           dev: seeds 1-2 (tune and look at these); held-out: seeds 101-103 (only to measure)
#   --seeds "S.."   override the set's seeds (non-negative integers, space-separated); the set name still
#                   names the folder DIR/<set> and the README
#   --detector yml  detector config for extract-dataset (default: its built-in settings)
#   --tune          first `spinstrike tune-detector` on each footage itself, then extract with the tuned config
#                   (skipped, with a note, when the command does not exist)
#   --compare       extract and score each footage twice: "before" with --detector (or the built-in settings),
#                   then "after tune-detector" with the config tune-detector learns on that footage (where it
#                   fails or does not exist: the "before" config, said so). Files per run in the footage folder:
#                   detections-defaults.csv / dataset-defaults.csv / extract-defaults.log / score-defaults.log
#                   and the same with -tuned; footage_score --summary lines in DIR/<set>/summary.tsv; the README
#                   opens with a summary table (one row per footage and detector, plus "all footage").
#                   Implies --tune's tuning (--tune with --compare changes nothing).
#   --throws N      throws per footage (default 6)
#   --keep          reuse footage already generated in OUT (same arguments give the same bytes)
#   -h, --help      this text
#
# Real footage is extracted with --y-hp 20 (the lfg flights' hitting plane, as run-pipeline.sh),
# render footage with the default plane. timestamps.csv is at mid-exposure: no --exposure-ms.
# A failed extraction (e.g. no throw kept) is recorded in the README instead of stopping the
# run; its detections are then made by footage_score --video (extract-dataset's own video
# path), since extract-dataset writes --detections-out only when it keeps a throw. Takes ~1-2 min per footage of 6 throws
# (twice that with --compare).
set -euo pipefail

# The usage block of the header above: from the synopsis to the first paragraph after the options.
usage() {
  awk '/^#   scripts\/detector-footage\.sh / { on = 1 } on && !/^#( |$)/ { exit } on && /^# [^ ]/ { exit }
       on { sub(/^# ?/, ""); print }' "$0" >&2
}
ARGS="$*"
BUILD=build
OUT=out/detector-footage
SET=dev
DETECTOR=""
TUNE=0
COMPARE=0
SEEDS_ARG=""
THROWS=6
KEEP=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) BUILD="${2:?--build: expected a folder}"; shift 2 ;;
    --out) OUT="${2:?--out: expected a folder}"; shift 2 ;;
    --set) SET="${2:?--set: expected dev or held-out}"; shift 2 ;;
    --detector) DETECTOR="${2:?--detector: expected a file}"; shift 2 ;;
    --seeds) SEEDS_ARG="${2?--seeds: expected seeds}"; shift 2 ;;
    --tune) TUNE=1; shift ;;
    --compare) COMPARE=1; shift ;;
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
SEEDS_TEXT="seeds $SEEDS"
if [[ -n "$SEEDS_ARG" ]]; then
  read -r -a seed_list <<< "$SEEDS_ARG"
  [[ ${#seed_list[@]} -gt 0 ]] || { echo "detector-footage.sh: --seeds: expected at least one seed" >&2; exit 2; }
  for s in "${seed_list[@]}"; do
    [[ "$s" =~ ^[0-9]+$ ]] || { echo "detector-footage.sh: --seeds: '$s' is not a non-negative integer" >&2; exit 2; }
  done
  SEEDS="${seed_list[*]}"
  SEEDS_TEXT="seeds $SEEDS (--seeds, instead of the $SET set's own)"
fi
if [[ $COMPARE == 1 ]]; then TUNE=1; fi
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
    if [[ $COMPARE == 1 ]]; then
      TUNE_NOTE="--compare asked for, but \`spinstrike tune-detector --help\` fails in this build: the \"after\" runs use the \"before\" config."
    else
      TUNE_NOTE="--tune asked for, but \`spinstrike tune-detector --help\` fails in this build: tuning skipped."
    fi
    echo "detector-footage.sh: $TUNE_NOTE" >&2
    TUNE=0
  fi
fi
if [[ -n "$DETECTOR" ]]; then BASE_TEXT="\`$DETECTOR\`"
else BASE_TEXT="extract-dataset's built-in settings (no --detector)"; fi
if [[ $COMPARE == 1 ]]; then
  DETECTOR_TEXT="compared per footage: before = $BASE_TEXT; after = tuned by \`spinstrike tune-detector\` on that footage"
elif [[ $TUNE == 1 ]]; then DETECTOR_TEXT="tuned per footage by \`spinstrike tune-detector\` on that footage"
else DETECTOR_TEXT="$BASE_TEXT"; fi
# The "before" config in a few words (summary table, --compare).
if [[ -n "$DETECTOR" ]]; then BASE_SHORT="$(basename "$DETECTOR")"; else BASE_SHORT="built-in settings"; fi

# Per footage (D, YHP set by the loop): the detector options of a run, DET.
DET=()
base_det() { DET=(); if [[ -n "$DETECTOR" ]]; then DET=(--detector "$DETECTOR"); fi; }
# tune-detector on footage D into D/detector.yml; sets DET to it, or (on failure) to the base
# config and appends the failure to NOTES. Returns 1 on failure.
tune() {
  step "$TITLE: tune-detector"
  rm -f "$D/detector.yml"
  if "$BIN" tune-detector --left-video "$D/left" --right-video "$D/right" --timestamps "$D/timestamps.csv" \
      --stereo "$D/stereo.yml" --out "$D/detector.yml" --report "$D/tune" > "$D/tune.log" 2>&1; then
    DET=(--detector "$D/detector.yml")
    return 0
  fi
  NOTES+=("tune-detector failed ($(last_line "$D/tune.log")): extracted with ${DETECTOR:-the built-in settings}")
  base_det
  return 1
}
# extract-dataset on the video of footage D with DET; files D/dataset$1.csv, D/detections$1.csv,
# D/extract$1.log ($1: "" or a suffix like -defaults). Sets EXTRACTED; a failure goes to NOTES.
extract() {
  local sfx="$1"
  step "$TITLE: extract-dataset on the video${sfx:+ ($sfx)}"
  rm -f "$D/dataset$sfx.csv" "$D/detections$sfx.csv"
  EXTRACTED=1
  if ! "$BIN" extract-dataset --left-video "$D/left" --right-video "$D/right" --timestamps "$D/timestamps.csv" \
      --stereo "$D/stereo.yml" "${DET[@]}" "${YHP[@]}" --out "$D/dataset$sfx.csv" --detections-out "$D/detections$sfx.csv" \
      --quiet > "$D/extract$sfx.log" 2>&1; then
    EXTRACTED=0
    NOTES+=("extract-dataset on the video failed: $(last_line "$D/extract$sfx.log")")
  fi
}
# footage_score on the run of suffix $1 (after extract), Markdown on stdout, title $2, and
# with $3 non-empty: --summary $3 and footage_score's own heading line left out.
score() {
  local sfx="$1" title="$2" summary="$3"
  local DS=() VIDEO=() SUM=()
  if [[ -f "$D/truth-dataset.csv" ]]; then
    if [[ -f "$D/dataset$sfx.csv" ]]; then DS=(--truth-dataset "$D/truth-dataset.csv" --dataset "$D/dataset$sfx.csv")
    elif [[ $EXTRACTED == 0 ]]; then DS=(--truth-dataset "$D/truth-dataset.csv" --dataset none); fi
  fi
  if [[ $EXTRACTED == 0 ]]; then
    # extract-dataset writes --detections-out only when it keeps a throw: the same video
    # path (OpenStereoVideo) run by footage_score gives the detections to score.
    echo "Detections from \`footage_score --video\` (extract-dataset's own video path; it writes \`--detections-out\` only when it keeps a throw)."
    echo
    VIDEO=(--video "$D" "${DET[@]}")
  fi
  if [[ -n "$summary" ]]; then SUM=(--summary "$summary"); fi
  if ! "$SCORE" --truth "$D/truth.csv" --detections "$D/detections$sfx.csv" "${DS[@]}" "${VIDEO[@]}" --title "$title" \
      "${SUM[@]}" 2> "$D/score$sfx.log" | if [[ -n "$summary" ]]; then sed '1{/^#### /{N;d}}'; else cat; fi; then
    echo "**footage_score failed: $(last_line "$D/score$sfx.log")**"
  fi
}
# --compare: one run (extract + score) of footage D with DET: section on stdout, its summary
# line (footage, group, detector label, footage_score's --summary fields; or "FAILED") to SUMMARY.
# $1 suffix, $2 group (before/after), $3 label, $4 seconds already spent (tuning) or "".
compare_run() {
  local sfx="$1" group="$2" label="$3" tuning="$4" t0 t1 one="$D/summary$1.tsv"
  t0=$(now)
  extract "$sfx"
  t1=$(now)
  rm -f "$one"
  echo "#### $label"
  echo
  echo "Files \`*$sfx.*\` in the footage folder. Times: ${tuning:+tuning $tuning s, }extraction $((t1 - t0)) s."
  echo
  for n in "${NOTES[@]}"; do echo "- **$n**"; done
  if [[ ${#NOTES[@]} -gt 0 ]]; then echo; fi
  score "$sfx" "$TITLE: $label" "$one"
  echo
  if [[ -s "$one" ]]; then
    printf '%s\t%s\t%s\t' "$TITLE" "$group" "$label" >> "$SUMMARY"
    tail -n 1 "$one" >> "$SUMMARY"
  else
    printf '%s\t%s\t%s\tFAILED\n' "$TITLE" "$group" "$label" >> "$SUMMARY"
  fi
}

mkdir -p "$OUT/$SET"
BODY="$OUT/$SET/.body.md"
SUMMARY="$OUT/$SET/summary.tsv"
: > "$BODY"
if [[ $COMPARE == 1 ]]; then : > "$SUMMARY"; fi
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
    FOOTAGE_LINE="Footage \`$D\` ($(grep -m1 '^- ' "$D/README.md" | sed 's/^- //'))."

    if [[ $COMPARE == 1 ]]; then
      {
        echo "### $TITLE"
        echo
        echo "$FOOTAGE_LINE Time for the footage: $((T1 - T0)) s."
        echo
        for n in "${NOTES[@]}"; do echo "- **$n**"; done
        if [[ ${#NOTES[@]} -gt 0 ]]; then echo; fi
      } >> "$BODY"
      NOTES=()
      base_det
      compare_run -defaults before "before ($BASE_SHORT)" "" >> "$BODY"
      NOTES=()
      T2=$(now)
      if [[ $TUNE == 0 ]]; then
        NOTES+=("tune-detector is not in this build: extracted with ${DETECTOR:-the built-in settings}")
        LABEL="after tune-detector (not in this build: $BASE_SHORT used)"
        base_det
      elif tune; then
        LABEL="after tune-detector"
      else
        LABEL="after tune-detector (FAILED: $BASE_SHORT used)"
      fi
      T3=$(now)
      compare_run -tuned after "$LABEL" "$((T3 - T2))" >> "$BODY"
      continue
    fi

    base_det
    if [[ $TUNE == 1 ]]; then tune || true; fi
    T2=$(now)
    extract ""
    T3=$(now)
    {
      echo "### $TITLE"
      echo
      echo "$FOOTAGE_LINE Times: footage $((T1 - T0)) s, tuning $((T2 - T1)) s, extraction $((T3 - T2)) s."
      echo
      for n in "${NOTES[@]}"; do echo "- **$n**"; done
      if [[ ${#NOTES[@]} -gt 0 ]]; then echo; fi
      score "" "Detections" ""
      echo
    } >> "$BODY"
  done
done
TOTAL=$(( $(now) - START ))

# The median centre error over all found images of each detector group (before, after):
# lines "group<TAB>median" (or "-").
group_medians() {
  local g m
  for g in before after; do
    m=$(awk -F'\t' -v g="$g" '$2 == g && $4 != "FAILED" && $NF != "" { n = split($NF, e, ","); for (i = 1; i <= n; i++) print e[i] }' "$SUMMARY" |
        sort -g | awk '{ v[NR - 1] = $1 } END { if (NR) printf "%.2f", v[int(0.5 * (NR - 1) + 0.5)]; else printf "-" }')
    printf '%s\t%s\n' "$g" "$m"
  done
}
# --compare: the summary table from SUMMARY's lines (see compare_run), one row per run, then an
# "all footage" row per detector group (sums over footage; median from group_medians in file $1).
summary_table() {
  echo "| footage | detector | images with the ball fully visible | found | within 1 px | within 1 px, contrast >= 20 | median error (px) | false detections | throws kept (video / truth) |"
  echo "|---|---|---|---|---|---|---|---|---|"
  awk -F'\t' -v before="before ($BASE_SHORT)" '
    function pct(n, of) { return of > 0 ? sprintf("%d (%.1f %%)", n, 100 * n / of) : "-" }
    function kept(v, t) { return (v == "" && t == "") ? "-" : ((v == "" ? "-" : v) " / " (t == "" ? "-" : t)) }
    # footage_score fields 10-12 (here $13-$15: visible, found, within 1 px with contrast >= 20;
    # empty for footage without contrast truth, absent from older footage_score lines).
    function contrast(w, of) { return of > 0 ? sprintf("%d of %d (%.1f %%)", w, of, 100 * w / of) : "-" }
    NR == FNR { median[$1] = $2; next }
    {
      g = $2
      if (!(g in runs)) { order[++ngroups] = g; runs[g] = 0; failed[g] = 0; nk[g] = 0 }
      runs[g]++
      if (g == "after" && $3 != "after tune-detector") untuned++
      if ($4 == "FAILED") { failed[g]++; printf "| %s | %s | footage_score failed | - | - | - | - | - | - |\n", $1, $3; next }
      vis[g] += $5; fnd[g] += $6; w1[g] += $7; fal[g] += $9; free[g] += $10
      if ($11 != "" && $12 != "") { kv[g] += $11; kt[g] += $12; nk[g]++ }
      hc = NF >= 16 && $13 != ""
      if (hc) { cv[g] += $13; cw[g] += $15 }
      printf "| %s | %s | %d | %s | %s | %s | %s | %s | %s |\n", $1, $3, $5, pct($6, $5), pct($7, $5),
             (hc ? contrast($15, $13) : "-"), ($8 == "" ? "-" : sprintf("%.2f", $8)), $9 " of " $10, kept($11, $12)
    }
    END {
      for (i = 1; i <= ngroups; i++) {
        g = order[i]
        ok = runs[g] - failed[g]
        foot = "**all footage**" (failed[g] ? " (" ok " of " runs[g] " runs; the others failed)" : "")
        k = nk[g] ? (kv[g] " / " kt[g] (nk[g] < ok ? " (" nk[g] " of " ok " footage)" : "")) : "-"
        det = g == "before" ? before : "after tune-detector" (untuned ? " (" untuned " of " runs[g] " untuned: the before config)" : "")
        printf "| %s | %s | %d | %s | %s | %s | %s | %s | %s |\n", foot, det,
               vis[g], pct(fnd[g], vis[g]), pct(w1[g], vis[g]), contrast(cw[g], cv[g]), (g in median ? median[g] : "-"),
               fal[g] " of " free[g], k
      }
    }' "$1" "$SUMMARY"
}

{
  echo "# The ball detector on footage it was not made for ($SET set)"
  echo
  echo "Made by \`scripts/detector-footage.sh $ARGS\` (throws per footage: $THROWS; $SEEDS_TEXT; both kinds) in $TOTAL s."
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
  if [[ $COMPARE == 1 ]]; then
    echo "## Summary: before and after tune-detector"
    echo
    echo "Per footage: first with $BASE_TEXT (\"before\"), then with the config \`spinstrike tune-detector\` learns on that"
    echo "footage (\"after\"). Found and within 1 px are of the images with the ball fully visible; the median error is"
    echo "over the found ones (\"all footage\": over all found images of that detector); false detections are of the"
    echo "ball-free images; \"contrast >= 20\": only the visible images where the ball differs from the image without it"
    echo "by >= 20 grey levels (truth.csv's contrast; the rest, e.g. a white ball lit from behind over the dark table,"
    echo "no detector can find). From footage_score's \`--summary\` lines in \`$SUMMARY\`."
    echo
    group_medians > "$OUT/$SET/.medians.tsv"
    summary_table "$OUT/$SET/.medians.tsv"
    rm -f "$OUT/$SET/.medians.tsv"
    echo
    echo "## Per footage"
    echo
  fi
  cat "$BODY"
} > "$OUT/README.md.tmp"
mv "$OUT/README.md.tmp" "$OUT/README.md"
rm -f "$BODY"
echo "wrote: $OUT/README.md" >&2
