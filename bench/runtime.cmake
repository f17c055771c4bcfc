# The runtime controller: per-frame update, planning with each predictor, a whole throw;
# counts heap allocations in the per-frame path (operator new replaced in the program).
spinstrike_bench(bench_runtime SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_runtime.cpp
  LIBS spinstrike_runtime spinstrike_fit spinstrike_fuzzy_io spinstrike_kinematics_io)
# The replaced operator new/delete pair malloc/free by design; GCC cannot see that.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bench_runtime.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-mismatched-new-delete")
