# spinstrike_closed_loop: simulate --strike — the runtime controller (the robot's decision
# path) on the simulator's triangulated points of every throw, the strike judge on the true
# ball, strikes.csv and the Table 5 analogue. Offline: the simulator's throws.
add_library(spinstrike_closed_loop src/closed_loop.cpp)
add_library(spinstrike::closed_loop ALIAS spinstrike_closed_loop)
target_include_directories(spinstrike_closed_loop PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_closed_loop PUBLIC spinstrike_runtime spinstrike_strike spinstrike_sim spinstrike_params
  PRIVATE spinstrike_io spinstrike_warnings)
