# Ball trajectories from N free-running cameras: the camera detections log, seed points,
# the continuous-time fit of the flight model to every camera's pixels with clock offsets
# and optional extrinsics refinement, leave-one-camera-out checks. Offline: Ceres + the
# runtime's Eigen lens and triangulation code; CSV through spinstrike_io.
find_package(Ceres REQUIRED)
add_library(spinstrike_tracks src/camera_log.cpp src/causal.cpp src/seed.cpp src/track_fit.cpp src/leave_one_out.cpp
  src/rig_tracking.cpp)
add_library(spinstrike::tracks ALIAS spinstrike_tracks)
target_include_directories(spinstrike_tracks PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_tracks PUBLIC spinstrike_triangulation spinstrike_physics spinstrike_base Eigen3::Eigen
  PRIVATE spinstrike_io Ceres::ceres spinstrike_warnings)
