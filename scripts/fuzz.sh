#!/usr/bin/env bash
# Longer libFuzzer runs of every parser (docs/reliability.md), opt-in, not part of test.sh:
#   scripts/fuzz.sh SECONDS_PER_TARGET [TARGET...]
# Builds build-fuzz/ like scripts/test.sh's smoke stage, then runs the targets (all six by
# default; SPINSTRIKE_FUZZ_JOBS at a time, default 1) at nice 19 from the seed corpora in
# tests/fuzz/corpus/. New inputs go to build-fuzz/fuzz-long/corpus-TARGET/, crashes to
# build-fuzz/fuzz-long/crash-TARGET-*; per-target executions land in
# build-fuzz/fuzz-long/summary.txt. Exit 1 when any target found a crash: copy the input
# to tests/fuzz/regressions/<corpus>/ with a name saying what it broke, and fix it.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:?usage: scripts/fuzz.sh SECONDS_PER_TARGET [TARGET...]}"
shift
declare -A CORPUS=([fuzz_csv]=csv [fuzz_dataset]=dataset [fuzz_params]=params [fuzz_imagelist]=imagelist
                   [fuzz_models]=models [fuzz_logs]=logs)
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(fuzz_csv fuzz_dataset fuzz_params fuzz_imagelist fuzz_models fuzz_logs)
JOBS="${SPINSTRIKE_FUZZ_JOBS:-1}"

cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPINSTRIKE_FUZZ=ON \
  -DSPINSTRIKE_SANITIZE=ON -DSPINSTRIKE_BUILD_BENCH=OFF -DSPINSTRIKE_TESTS_NEED_APP=OFF >/dev/null
cmake --build build-fuzz -j"${SPINSTRIKE_JOBS:-2}" --target "${TARGETS[@]}"

OUT=build-fuzz/fuzz-long
mkdir -p "$OUT"
run_one() {
  local t=$1 bin
  bin=$(find build-fuzz/tests/fuzz -name "$t" -type f -perm -u+x | head -n 1)
  mkdir -p "$OUT/corpus-$t"
  nice -n 19 "$bin" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$OUT/crash-$t-" "$OUT/corpus-$t" "tests/fuzz/corpus/${CORPUS[$t]}" \
    >"$OUT/$t.log" 2>&1 || true
  local execs crashes
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$OUT/$t.log" | awk '{print $2}' | tail -n 1)
  crashes=$(find "$OUT" -maxdepth 1 -name "crash-$t-*" -o -maxdepth 1 -name "oom-$t-*" -o -maxdepth 1 -name "timeout-$t-*" | wc -l)
  echo "$t: ${execs:-?} executions in ${SECONDS_PER_TARGET} s, $crashes crash/oom/timeout inputs" | tee -a "$OUT/summary.txt"
}
echo "== $(date -u +%FT%TZ) ${SECONDS_PER_TARGET} s per target" >>"$OUT/summary.txt"
running=0
for t in "${TARGETS[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n; running=$((running - 1)); fi
done
wait
! ls "$OUT"/crash-* "$OUT"/oom-* "$OUT"/timeout-* >/dev/null 2>&1
