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
# A held-out test set for the detector (issue "The ball detector on footage it was not made
# for"): footage_testset writes a stereo image-folder video with per-frame truth (kind real:
# lfg flights composited onto the real backgrounds; kind render: the project's renderer with
# other balls and lights), footage_score scores extract-dataset's detections against it;
# scripts/detector-footage.sh runs both on the dev and held-out seeds. footage_testset does
# not link the detector (the footage does not depend on what it measures); footage_score
# links extract-dataset's video path for footage on which extract-dataset keeps no throw.
add_executable(footage_testset ${CMAKE_CURRENT_SOURCE_DIR}/footage_testset.cpp)
target_link_libraries(footage_testset PRIVATE spinstrike_render spinstrike_sim spinstrike_rig_import spinstrike_params
  spinstrike_io opencv_imgcodecs opencv_imgproc spinstrike_warnings)
target_compile_definitions(footage_testset PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(footage_testset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
add_executable(footage_score ${CMAKE_CURRENT_SOURCE_DIR}/footage_score.cpp)
target_link_libraries(footage_score PRIVATE spinstrike_dataset spinstrike_vision spinstrike_io spinstrike_warnings)
set_target_properties(footage_score PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
