spinstrike_bench(bench_vision SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_vision.cpp
  LIBS spinstrike_vision spinstrike_render spinstrike_sim opencv_imgproc)
# The synthetic scene generator is shared with tests/vision.
target_include_directories(bench_vision PRIVATE ${PROJECT_SOURCE_DIR}/tests/vision)
