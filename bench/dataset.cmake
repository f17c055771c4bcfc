spinstrike_bench(bench_dataset SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_dataset.cpp
  LIBS spinstrike_dataset spinstrike_sim)
