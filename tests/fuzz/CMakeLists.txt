# libFuzzer targets for every parser (opt-in: -DSPINSTRIKE_FUZZ=ON with clang++).
# Each target also becomes a short bounded ctest run (label "fuzz") over its seed corpus;
# longer runs: scripts/fuzz.sh SECONDS_PER_TARGET (docs/reliability.md).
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
# fccp's LineReader allocates 3 x 16 MB per reader; under ASan that allocation (mmap and
# shadow poisoning) costs more than the parse, so the fuzzers link a copy of lib/io's
# csv.cpp built against fccp with 64 KB blocks. Same code, only the longest accepted line
# shrinks from 16 MB to 64 KB, which fuzz inputs (-max_len) never reach anyway -- and the
# "line is too long" path becomes reachable. The product keeps the Debian header as is.
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)
file(READ ${FCCP_INCLUDE_DIR}/libfccp/csv.h fccp_text)
string(REPLACE "static const int block_len = 1<<24;" "static const int block_len = 1<<16;" fccp_small "${fccp_text}")
if(fccp_small STREQUAL fccp_text)
  message(FATAL_ERROR "libfccp/csv.h: block_len not found; update tests/fuzz/CMakeLists.txt")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fccp-small/libfccp/csv.h "${fccp_small}")
# An OBJECT library: its csv.o is linked into every fuzzer ahead of libspinstrike_io.a, so
# the archive's csv.o (whose symbols are then all defined) is never pulled in.
add_library(fuzz_small_csv OBJECT ${PROJECT_SOURCE_DIR}/lib/io/src/csv.cpp)
target_include_directories(fuzz_small_csv SYSTEM BEFORE PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/fccp-small)
target_link_libraries(fuzz_small_csv PUBLIC spinstrike_io PRIVATE Threads::Threads)

spinstrike_fuzzer(fuzz_csv SOURCES fuzz_csv.cpp LIBS fuzz_small_csv spinstrike_io CORPUS csv)
spinstrike_fuzzer(fuzz_dataset SOURCES fuzz_dataset.cpp LIBS fuzz_small_csv spinstrike_io CORPUS dataset)
spinstrike_fuzzer(fuzz_params SOURCES fuzz_params.cpp LIBS spinstrike_sim spinstrike_io spinstrike_params spinstrike_rig_import CORPUS params)
spinstrike_fuzzer(fuzz_imagelist SOURCES fuzz_imagelist.cpp LIBS spinstrike_calib CORPUS imagelist)
spinstrike_fuzzer(fuzz_models SOURCES fuzz_models.cpp
  LIBS spinstrike_fuzzy_io spinstrike_params spinstrike_fit CORPUS models)
spinstrike_fuzzer(fuzz_logs SOURCES fuzz_logs.cpp
  LIBS fuzz_small_csv spinstrike_dataset spinstrike_fit spinstrike_sim CORPUS logs)
target_compile_definitions(fuzz_logs PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
