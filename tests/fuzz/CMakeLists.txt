# libFuzzer targets for every parser (opt-in: -DSPINSTRIKE_FUZZ=ON with clang++).
# Each target also becomes a short bounded ctest run (label "fuzz") over its seed corpus;
# longer runs: build-fuzz/tests/fuzz/fuzz_csv -max_total_time=3600 tests/fuzz/corpus/csv
if(NOT SPINSTRIKE_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SPINSTRIKE_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
# The test run is deterministic (fixed seed and number of runs) so CI cannot fail at random;
# long runs for finding new crashes are separate (see above).
set(SPINSTRIKE_FUZZ_RUNS 200 CACHE STRING "Inputs per fuzz target in the test run")
function(spinstrike_fuzzer name)
  cmake_parse_arguments(F "" "CORPUS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  # New inputs go to a scratch corpus in the build tree; the seeds in the source tree stay as
  # they are. Crashes are written as build-fuzz/tests/fuzz/crash-<target>-*.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME Fuzz.${name}
    COMMAND ${name} -runs=${SPINSTRIKE_FUZZ_RUNS} -seed=1 -rss_limit_mb=2048 -timeout=10
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}- ${scratch}
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_CORPUS})
  set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()
spinstrike_fuzzer(fuzz_csv SOURCES fuzz_csv.cpp LIBS spinstrike_io CORPUS csv)
spinstrike_fuzzer(fuzz_dataset SOURCES fuzz_dataset.cpp LIBS spinstrike_io CORPUS dataset)
spinstrike_fuzzer(fuzz_params SOURCES fuzz_params.cpp LIBS spinstrike_sim spinstrike_io CORPUS params)
