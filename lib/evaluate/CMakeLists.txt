# spinstrike_evaluate: the runtime controller over recorded throws — evaluate-dataset, replay,
# the predictions CSV and the evaluation report; a simulated dataset against the simulator's
# truth (its truth files and flight model through spinstrike_sim). Offline (the dataset's log
# readers, PLplot reports through spinstrike_report); no optimiser.
add_library(spinstrike_evaluate src/evaluate.cpp src/replay.cpp src/report.cpp src/truth.cpp)
add_library(spinstrike::evaluate ALIAS spinstrike_evaluate)
target_include_directories(spinstrike_evaluate PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_evaluate PUBLIC spinstrike_runtime spinstrike_params spinstrike_dataset spinstrike_sim
  spinstrike_tracks
  PRIVATE spinstrike_report spinstrike_warnings)
