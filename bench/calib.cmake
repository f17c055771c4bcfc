spinstrike_bench(bench_calib SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_calib.cpp
  LIBS spinstrike_calib opencv_calib3d)
target_include_directories(bench_calib PRIVATE ${PROJECT_SOURCE_DIR}/tests/calib)  # synthetic.hpp
