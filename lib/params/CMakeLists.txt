# spinstrike_params: every parameter file (stereo.yml, regressors.yml, physics.yml,
# fuzzy.yml, robot.yml, strike.yml, extract.yml, rig.yml) and the parameter folder. OpenCV core
# (FileStorage) and calib3d (stereo.yml's derived keys) on top of the runtime's value types;
# no optimiser. Installed with the runtime: a robot program loads its folder with it.
add_library(spinstrike_params src/stereo_file.cpp src/stereo_geometry.cpp src/regressors_file.cpp
  src/fuzzy_file.cpp src/robot_file.cpp src/strike_file.cpp src/extract_file.cpp src/folder.cpp src/rig_file.cpp
  src/practice_file.cpp)
add_library(spinstrike::params ALIAS spinstrike_params)
target_include_directories(spinstrike_params PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_params PUBLIC spinstrike_runtime spinstrike_strike spinstrike_io opencv_core
  PRIVATE opencv_calib3d spinstrike_warnings)
spinstrike_install(spinstrike_params)
