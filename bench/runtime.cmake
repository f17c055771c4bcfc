# The runtime controller: per-frame update, planning with each predictor, a whole throw;
# counts heap allocations in the per-frame path (tests/common/allocation_counter.cpp).
spinstrike_bench(bench_runtime SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_runtime.cpp
    ${PROJECT_SOURCE_DIR}/tests/common/allocation_counter.cpp
  LIBS spinstrike_runtime spinstrike_fit spinstrike_fuzzy_io spinstrike_params)
