# spinstrike::render — synthetic camera images of the simulated rig (ball frames, videos,
# chessboard pairs). Offline: OpenCV imgproc/imgcodecs/videoio on top of the simulator.
add_library(spinstrike_render src/camera_renderer.cpp src/log_renderer.cpp src/chessboards.cpp)
add_library(spinstrike::render ALIAS spinstrike_render)
target_include_directories(spinstrike_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_render PUBLIC spinstrike_sim opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d spinstrike_warnings)
