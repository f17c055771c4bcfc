#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the full test suite:
#   1. AddressSanitizer + UndefinedBehaviorSanitizer on the parser and runtime test binaries
#      (build-asan/; skip with SPINSTRIKE_SKIP_SANITIZERS=1);
#   2. a short libFuzzer run of every parser with clang (build-fuzz/; skip with
#      SPINSTRIKE_SKIP_FUZZ=1; SPINSTRIKE_FUZZ_RUNS inputs per target, default 200, seed 1;
#      SPINSTRIKE_FUZZ_TARGETS to choose targets; longer runs: scripts/fuzz.sh SECONDS);
#   3. ctest on the Release build, last, so its summary closes the output (slow checks are
#      opt-in: SPINSTRIKE_TEST_LABELS=slow).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BUILD_DIR="${SPINSTRIKE_BUILD_DIR:-build}"
JOBS="${SPINSTRIKE_JOBS:-2}"

if [ "${SPINSTRIKE_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "== 1. ASan + UBSan (build-asan)"
  SAN_TESTS=(io_test params_test physics_test features_test predict_test fuzzy_test kinematics_test realtime_test
             strike_test stereo_test stereo_opencv_test sim_test vision_test controller_robustness_test
             fuzz_regressions_test)
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DSPINSTRIKE_SANITIZE=ON \
    -DSPINSTRIKE_BUILD_BENCH=OFF -DSPINSTRIKE_TESTS_NEED_APP=OFF >/dev/null
  cmake --build build-asan -j"$JOBS" --target "${SAN_TESTS[@]}"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  for t in "${SAN_TESTS[@]}"; do
    bin=$(find build-asan/tests -name "$t" -type f -perm -u+x | head -n 1)
    echo "-- $t (sanitized)"
    "$bin" --gtest_brief=1
  done
fi

if [ "${SPINSTRIKE_SKIP_FUZZ:-0}" != 1 ]; then
  echo "== 2. libFuzzer smoke run (build-fuzz)"
  cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPINSTRIKE_FUZZ=ON \
    -DSPINSTRIKE_SANITIZE=ON -DSPINSTRIKE_BUILD_BENCH=OFF -DSPINSTRIKE_TESTS_NEED_APP=OFF \
    -DSPINSTRIKE_FUZZ_RUNS="${SPINSTRIKE_FUZZ_RUNS:-200}" >/dev/null
  read -r -a FUZZ_TARGETS <<<"${SPINSTRIKE_FUZZ_TARGETS:-fuzz_csv fuzz_dataset fuzz_params fuzz_imagelist fuzz_models fuzz_logs}"
  cmake --build build-fuzz -j"$JOBS" --target "${FUZZ_TARGETS[@]}"
  (cd build-fuzz && ctest --output-on-failure -L fuzz -R "$(IFS='|'; echo "${FUZZ_TARGETS[*]}")")
fi

echo "== 3. test suite ($BUILD_DIR)"
(
  cd "$BUILD_DIR"
  if [ -n "${SPINSTRIKE_TEST_LABELS:-}" ]; then
    ctest --output-on-failure -j"$JOBS" -L "${SPINSTRIKE_TEST_LABELS}"
  else
    ctest --output-on-failure -j"$JOBS" -LE "slow|fuzz"
  fi
)
