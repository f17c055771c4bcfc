# spinstrike_runtime: the robot's per-frame controller (tracking, planning at point 11,
# refinement), fed 3-D points or stereo pixel detections. Runtime: Eigen only, built from the
# features, predict, fuzzy, kinematics and triangulation targets; the parameter folder is loaded by spinstrike_params.
add_library(spinstrike_runtime src/controller.cpp)
add_library(spinstrike::runtime ALIAS spinstrike_runtime)
target_include_directories(spinstrike_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_runtime PUBLIC spinstrike_features spinstrike_predict spinstrike_fuzzy
  spinstrike_kinematics spinstrike_triangulation spinstrike_base Eigen3::Eigen PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_runtime)
