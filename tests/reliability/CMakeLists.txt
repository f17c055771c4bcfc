# The bad-input suite (docs/reliability.md): one table per command, one ctest case per row,
# each running the spinstrike executable on a broken file. The valid fixture the rows are
# made from is built once per build of the executable under the build tree.
spinstrike_test(reliability_test SOURCES bad_input_test.cpp fixture.cpp tables.cpp LIBS spinstrike_base LABELS cli)
target_include_directories(reliability_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(reliability_test PRIVATE SPINSTRIKE_RELIABILITY_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
# The runtime controller on random and adversarial frame streams; counts operator new in
# its own binary (tests/common/allocation_counter.hpp). Also run under ASan/UBSan.
spinstrike_test(controller_robustness_test SOURCES controller_robustness_test.cpp ../common/allocation_counter.cpp
  LIBS spinstrike_runtime spinstrike_fit spinstrike_fuzzy_io spinstrike_params)
# The fuzzers' crash inputs (tests/fuzz/regressions/) in the normal build; in the ASan list.
spinstrike_test(fuzz_regressions_test SOURCES fuzz_regressions_test.cpp
  LIBS spinstrike_calib spinstrike_fit spinstrike_fuzzy_io spinstrike_params spinstrike_sim spinstrike_io)
