# stereo.yml's OpenCV matrices into the Eigen triangulation (spinstrike_triangulation):
# offline, OpenCV core only.
add_library(spinstrike_stereo src/stereo.cpp)
add_library(spinstrike::stereo ALIAS spinstrike_stereo)
set_property(GLOBAL APPEND PROPERTY SPINSTRIKE_APP_LIBS spinstrike_stereo)
target_include_directories(spinstrike_stereo PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_stereo PUBLIC spinstrike_triangulation spinstrike_io Eigen3::Eigen opencv_core
  PRIVATE spinstrike_warnings)
