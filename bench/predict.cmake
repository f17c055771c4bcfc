spinstrike_bench(bench_predict SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_predict.cpp LIBS spinstrike_predict)
