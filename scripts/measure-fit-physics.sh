#!/usr/bin/env bash
# Opt-in (not part of scripts/test.sh): CPU time and peak RSS of `spinstrike fit-physics` on
# the bundled real flights repeated N times (default 10: 3650 flights, ~1 M samples), to show
# that its memory grows with the samples, not with samples x flights (docs/physics.md,
# "fit-physics at scale"). Also runs the bundled flights once for the per-flight cost.
#
#   scripts/measure-fit-physics.sh [--copies N] [--keep]
#
# Environment: BUILD (default build), OUT (default ${TMPDIR:-/tmp}/spinstrike-fit-physics).
# CPU: ~70 s per 365 flights (one core); disk: ~4 MB per copy.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
OUT=${OUT:-${TMPDIR:-/tmp}/spinstrike-fit-physics}
BIN="$BUILD/apps/spinstrike/spinstrike"
SRC=data/real/lfg-launcher
copies=10
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --copies) copies="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "measure-fit-physics.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$BIN" ] || { echo "measure-fit-physics.sh: $BIN not built (scripts/build.sh)" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "measure-fit-physics.sh: needs /usr/bin/time (apt-get install time)" >&2; exit 1; }
mkdir -p "$OUT"

# N copies of the log one after another (each shifted past the last by a 2 s gap), and the
# flights table with the same shifts and fresh flight numbers.
span=$(awk -F, 'NR > 1 { t = $2 } END { printf "%.3f", t + 2000 }' "$SRC/positions.csv")
flights=$(awk 'END { print NR - 1 }' "$SRC/throws.csv")
awk -F, -v OFS=, -v n="$copies" -v span="$span" '
  NR == 1 { print; next } { rows[NR] = $0 }
  END { frame = 0; for (c = 0; c < n; ++c) for (i = 2; i <= NR; ++i) { split(rows[i], f, ",");
        printf "%d,%.3f,%s,%s,%s\n", ++frame, f[2] + c * span, f[3], f[4], f[5] } }' \
  "$SRC/positions.csv" > "$OUT/positions-x$copies.csv"
awk -F, -v OFS=, -v n="$copies" -v span="$span" -v flights="$flights" '
  NR == 1 { print; for (k = 1; k <= NF; ++k) col[$k] = k; next } { rows[NR] = $0 }
  END { for (c = 0; c < n; ++c) for (i = 2; i <= NR; ++i) { split(rows[i], f, ",");
        f[col["throw"]] += c * flights; f[col["t_first_ms"]] = sprintf("%.3f", f[col["t_first_ms"]] + c * span);
        line = f[1]; for (k = 2; k <= length(f); ++k) line = line "," f[k]; print line } }' \
  "$SRC/throws.csv" > "$OUT/throws-x$copies.csv"

run() {  # label, positions, throws
  /usr/bin/time -v "$BIN" fit-physics --positions "$2" --throws "$3" --out "$OUT/physics-$1.yml" --quiet \
    > "$OUT/$1.out" 2> "$OUT/$1.time" || { tail -5 "$OUT/$1.time" >&2; exit 1; }
  local cpu rss
  cpu=$(awk -F': ' '/User time/ { u = $2 } /System time/ { s = $2 } END { printf "%.1f", u + s }' "$OUT/$1.time")
  rss=$(awk -F': ' '/Maximum resident/ { printf "%.0f", $2 / 1024 }' "$OUT/$1.time")
  echo "$1: $(grep -c . "$2") samples, $(head -1 "$OUT/$1.out" | sed 's/ (.*//'), CPU $cpu s, peak RSS $rss MB"
  grep "CPU: each flight" "$OUT/$1.out" | sed 's/^ */  /'
}
run x1 "$SRC/positions.csv" "$SRC/throws.csv"
run "x$copies" "$OUT/positions-x$copies.csv" "$OUT/throws-x$copies.csv"
[ "$keep" = 1 ] || rm -f "$OUT/positions-x$copies.csv" "$OUT/throws-x$copies.csv"
