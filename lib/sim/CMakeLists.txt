add_library(spinstrike_sim src/scenario.cpp src/launcher.cpp src/rig.cpp src/simulate.cpp src/truth.cpp src/random.cpp)
add_library(spinstrike::sim ALIAS spinstrike_sim)
target_include_directories(spinstrike_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_sim PUBLIC spinstrike_physics spinstrike_params spinstrike_io opencv_core opencv_calib3d
  PRIVATE opencv_imgproc spinstrike_warnings)
