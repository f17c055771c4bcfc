# The whole pipeline per stereo frame (detection in two rendered 1280x1024 images,
# triangulation, the runtime controller), with heap allocations counted per frame.
spinstrike_bench(bench_pipeline SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.cpp
    ${PROJECT_SOURCE_DIR}/tests/common/allocation_counter.cpp
  LIBS spinstrike_runtime spinstrike_vision spinstrike_params spinstrike_render spinstrike_sim spinstrike_fit
       spinstrike_fuzzy_io spinstrike_params opencv_core)
