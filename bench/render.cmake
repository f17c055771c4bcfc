spinstrike_bench(bench_render SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_render.cpp
  LIBS spinstrike_render opencv_imgcodecs opencv_videoio)
