spinstrike_bench(bench_vision SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_vision.cpp
  LIBS spinstrike_vision spinstrike_render spinstrike_sim opencv_imgproc)
# The synthetic scene generator is shared with tests/vision.
target_include_directories(bench_vision PRIVATE ${PROJECT_SOURCE_DIR}/tests/vision)
# The detector on balls composited onto the bundled real camera backgrounds (docs/vision.md
# "Real backgrounds"): a CLI that prints found / centre error / false detections per ball kind.
add_executable(detector_footage_study ${CMAKE_CURRENT_SOURCE_DIR}/detector_footage_study.cpp)
target_link_libraries(detector_footage_study PRIVATE spinstrike_vision opencv_imgcodecs opencv_imgproc spinstrike_warnings)
target_compile_definitions(detector_footage_study PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(detector_footage_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
