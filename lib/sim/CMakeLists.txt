# spinstrike_sim: scenarios, launcher and flight, the stereo pair and the free-running cameras,
# the logs and truth files of a run. Offline: OpenCV (calib3d for the positions log's
# triangulation), the parameter files (stereo.yml, rig.yml) and the rig types of triangulation.
add_library(spinstrike_sim src/scenario.cpp src/launcher.cpp src/rig.cpp src/simulate.cpp src/free_running.cpp
  src/truth.cpp src/random.cpp)
add_library(spinstrike::sim ALIAS spinstrike_sim)
target_include_directories(spinstrike_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_sim PUBLIC spinstrike_physics spinstrike_params spinstrike_triangulation spinstrike_io
  opencv_core opencv_calib3d PRIVATE opencv_imgproc spinstrike_warnings)
