# Stereo calibration (offline): chessboard detection (OpenCV), joint refinement and
# covariance (Ceres, sparse Schur with SuiteSparse), the calibration report.
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)
add_library(spinstrike_calib src/inputs.cpp src/detect.cpp src/refine.cpp src/calibrate.cpp src/world.cpp
  src/report.cpp)
add_library(spinstrike::calib ALIAS spinstrike_calib)
target_include_directories(spinstrike_calib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_calib PUBLIC spinstrike_params spinstrike_io opencv_core
  PRIVATE opencv_calib3d opencv_imgproc opencv_imgcodecs Ceres::ceres spinstrike_report Threads::Threads
  spinstrike_warnings)
