# spinstrike_runtime_io: offline half of the runtime — LoadParams (stereo.yml,
# regressors.yml, fuzzy.yml, robot.yml [, extract.yml] from one folder, cross-checked),
# stereo detections -> controller frames, and the replay loop behind `spinstrike replay`.
# Links the *_io loaders (OpenCV FileStorage), stereo and dataset (log sources).
add_library(spinstrike_runtime_io src/load.cpp src/replay.cpp)
add_library(spinstrike::runtime_io ALIAS spinstrike_runtime_io)
set_property(GLOBAL APPEND PROPERTY SPINSTRIKE_APP_LIBS spinstrike_runtime_io)
target_include_directories(spinstrike_runtime_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_runtime_io PUBLIC spinstrike_runtime spinstrike_io spinstrike_stereo
  spinstrike_dataset PRIVATE spinstrike_fit spinstrike_fuzzy_io spinstrike_kinematics_io spinstrike_warnings)
