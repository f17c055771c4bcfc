# Stereo triangulation of ball detections in raw pixels: undistortion, epipolar gating,
# optimal (Lindstrom) triangulation, world frame. Runtime: Eigen only, allocation-free per
# call; the runtime controller takes pixel detections through it. spinstrike_params builds
# it from stereo.yml's OpenCV matrices.
add_library(spinstrike_triangulation src/triangulation.cpp src/rig_triangulator.cpp)
add_library(spinstrike::triangulation ALIAS spinstrike_triangulation)
target_include_directories(spinstrike_triangulation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_triangulation PUBLIC spinstrike_base Eigen3::Eigen PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_triangulation)
