# A robot control loop on the runtime controller: parameters loaded once at start-up
# (spinstrike_params), then one Controller::Update per camera frame (spinstrike_runtime).
# No optimiser, no video I/O: what the robot's program links.
add_executable(control_loop_example main.cpp)
target_link_libraries(control_loop_example PRIVATE spinstrike_runtime spinstrike_params spinstrike_warnings)
