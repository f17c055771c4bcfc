#!/usr/bin/env bash
# Opt-in (not part of scripts/test.sh): peak RSS of `spinstrike extract-dataset` on long
# inputs, to show that extraction streams its input (docs/dataset.md, "Memory").
#
#   scripts/measure-memory.sh [--video-seconds S ...] [--csv-frames N] [--keep]
#   scripts/measure-memory.sh --image-loop-frames N
#
# For each S (default 600 = 10 minutes at 60 fps = 36 000 stereo frames) it simulates enough
# throws of the paper scenario, renders all of them as stereo video (`simulate --render
# video`), runs `/usr/bin/time -v spinstrike extract-dataset --left-video ... --right-video
# ...` and prints the rendering time and the peak RSS; the video is deleted afterwards unless
# --keep. Then it simulates a detections log of at least N frames (default 1 000 000) and
# measures `extract-dataset --detections` the same way.
# Disk: the lossless video takes ~4.4 MB per stereo frame (noise sd 2 does not compress):
# 10 minutes need ~160 GB free in $OUT. CPU: ~50 ms per stereo frame to render and write,
# ~30 ms to extract (one core).
# --image-loop-frames N (e.g. 36000 = 10 minutes at 60 fps) instead renders 10 throws as
# PNG image folders once and extracts N stereo frames from folders of symbolic links that
# loop them (fresh, increasing timestamps per loop): the long input takes no disk. PNG
# decoding costs ~55 ms CPU per stereo frame (36 000 frames: ~35 min).
# Environment: BUILD (default build), OUT (default ${TMPDIR:-/tmp}/spinstrike-memory).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
OUT=${OUT:-${TMPDIR:-/tmp}/spinstrike-memory}
BIN="$BUILD/apps/spinstrike/spinstrike"
CONFIG=configs/paper-scenario.yml
seconds=()
csv_frames=1000000
keep=0
loop_frames=0
while [ $# -gt 0 ]; do
  case "$1" in
    --video-seconds) seconds+=("$2"); shift 2 ;;
    --csv-frames) csv_frames="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --image-loop-frames) loop_frames="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "measure-memory.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ ${#seconds[@]} -gt 0 ] || seconds=(600)
[ -x "$BIN" ] || { echo "measure-memory.sh: $BIN not built (cmake --build $BUILD --target spinstrike)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "measure-memory.sh: /usr/bin/time missing (apt-get install time)" >&2; exit 1; }
mkdir -p "$OUT"

# Peak RSS in MB from a `/usr/bin/time -v` log.
rss_mb() { awk -F: '/Maximum resident set size/ {printf "%.1f", $2 / 1024}' "$1"; }
wall() { awk '/Elapsed \(wall clock\)/ {print $NF}' "$1"; }

if [ "$loop_frames" -gt 0 ]; then
  dir="$OUT/image_loop"
  rm -rf "$dir"
  echo "== image folders: $loop_frames stereo frames looping 10 rendered throws"
  "$BIN" simulate --config "$CONFIG" --out "$dir/src" --throws 10 --seed 5 --render images --quiet | grep rendered
  python3 - "$dir" "$loop_frames" <<'PY'
import csv, os, sys
d, n = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(f"{d}/src/frames.csv")))
period = float(rows[-1]["t_ms"]) - float(rows[0]["t_ms"]) + 1000.0  # 1 s idle between loops
for cam in ("left", "right"):
    os.makedirs(f"{d}/{cam}")
with open(f"{d}/frames.csv", "w") as f:
    f.write("frame,t_ms\n")
    for i in range(n):
        loop, k = divmod(i, len(rows))
        name = "frame_%06d.png" % int(rows[k]["frame"])
        for cam in ("left", "right"):
            os.symlink(f"{d}/src/{cam}/{name}", f"{d}/{cam}/frame_{i:07d}.png")
        f.write(f"{i},{float(rows[k]['t_ms']) + loop * period:.6f}\n")
PY
  /usr/bin/time -v "$BIN" extract-dataset --left-video "$dir/left" --right-video "$dir/right" \
    --timestamps "$dir/frames.csv" --exposure-ms 4 --stereo "$dir/src/stereo.yml" --out "$dir/dataset.csv" \
    --quiet >"$OUT/extract_loop.out" 2>"$OUT/extract_loop.time"
  echo "   extract-dataset (image folders, $loop_frames stereo frames): peak RSS $(rss_mb "$OUT/extract_loop.time") MB," \
    "wall $(wall "$OUT/extract_loop.time"), $(($(wc -l <"$dir/dataset.csv") - 1)) throws"
  exit 0
fi

# A rendered throw has ~58 video frames (its flight plus 3 idle frames each side).
for s in "${seconds[@]}"; do
  frames=$((s * 60))
  throws=$(((frames + 57) / 58))
  dir="$OUT/video_${s}s"
  rm -rf "$dir"
  echo "== video: ${s} s at 60 fps (~${frames} stereo frames, ${throws} throws)"
  /usr/bin/time -v "$BIN" simulate --config "$CONFIG" --out "$dir" --throws "$throws" --seed 5 \
    --render video --quiet >"$OUT/simulate_${s}s.out" 2>"$OUT/simulate_${s}s.time"
  grep -h "rendered" "$OUT/simulate_${s}s.out" || true
  n=$(($(wc -l <"$dir/frames.csv") - 1))
  echo "   simulate + render: $n stereo frames, wall $(wall "$OUT/simulate_${s}s.time"), $(du -sh "$dir" | cut -f1) on disk"
  /usr/bin/time -v "$BIN" extract-dataset --left-video "$dir/left.avi" --right-video "$dir/right.avi" \
    --timestamps "$dir/frames.csv" --exposure-ms 4 --stereo "$dir/stereo.yml" --out "$dir/dataset.csv" \
    --quiet >"$OUT/extract_${s}s.out" 2>"$OUT/extract_${s}s.time"
  echo "   extract-dataset (video, $n stereo frames): peak RSS $(rss_mb "$OUT/extract_${s}s.time") MB," \
    "wall $(wall "$OUT/extract_${s}s.time"), $(($(wc -l <"$dir/dataset.csv") - 1)) throws"
  [ "$keep" = 1 ] || rm -f "$dir/left.avi" "$dir/right.avi"
done

# The detections log: ~98 log frames per kept throw.
throws=$(((csv_frames + 97) / 98))
dir="$OUT/csv"
rm -rf "$dir"
echo "== detections log: >= ${csv_frames} frames (${throws} throws)"
"$BIN" simulate --config "$CONFIG" --out "$dir" --throws "$throws" --seed 6 --quiet >/dev/null
n=$(($(wc -l <"$dir/detections.csv") - 1))
/usr/bin/time -v "$BIN" extract-dataset --detections "$dir/detections.csv" --stereo "$dir/stereo.yml" \
  --out "$dir/dataset.csv" --report "$dir/report" --quiet >"$OUT/extract_csv.out" 2>"$OUT/extract_csv.time"
echo "   extract-dataset (detections CSV, $n frames, with --report): peak RSS $(rss_mb "$OUT/extract_csv.time") MB," \
  "wall $(wall "$OUT/extract_csv.time"), $(($(wc -l <"$dir/dataset.csv") - 1)) throws"
