# extract-dataset: segmentation, labels and the dataset CSV from positions or detections
# logs (offline: OpenCV via io/stereo; the features themselves are the runtime's Eigen code).
add_library(spinstrike_dataset src/sources.cpp src/extract.cpp src/report.cpp src/video.cpp src/tune_detector.cpp)
add_library(spinstrike::dataset ALIAS spinstrike_dataset)
target_include_directories(spinstrike_dataset PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_dataset PUBLIC spinstrike_features spinstrike_params spinstrike_io
  spinstrike_vision Eigen3::Eigen PRIVATE opencv_videoio opencv_imgcodecs spinstrike_report spinstrike_warnings)
