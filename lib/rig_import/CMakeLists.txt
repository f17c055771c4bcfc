# Other tools' camera calibrations (ROS camera_info YAML, OpenCV FileStorage, stereo_calib
# output, stereo.yml) into the project's rig types: import-rig. Offline: OpenCV core and
# calib3d, yaml-cpp for the YAML OpenCV's parser rejects (PyYAML/ROS block lists). Not part
# of spinstrike_params, which a robot program links.
find_package(yaml-cpp REQUIRED)
add_library(spinstrike_rig_import src/import_rig.cpp)
add_library(spinstrike::rig_import ALIAS spinstrike_rig_import)
target_include_directories(spinstrike_rig_import PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_rig_import PUBLIC spinstrike_params spinstrike_triangulation
  PRIVATE opencv_core opencv_calib3d yaml-cpp spinstrike_warnings)
