spinstrike_bench(bench_simulate SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_simulate.cpp LIBS spinstrike_sim)
