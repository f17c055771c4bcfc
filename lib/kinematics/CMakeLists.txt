# spinstrike_kinematics: posture, inverse kinematics, swing profile and racket state.
# Runtime-safe: Eigen only.
add_library(spinstrike_kinematics src/kinematics.cpp src/validate.cpp)
add_library(spinstrike::kinematics ALIAS spinstrike_kinematics)
target_include_directories(spinstrike_kinematics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_kinematics PUBLIC spinstrike_base Eigen3::Eigen PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_kinematics)
