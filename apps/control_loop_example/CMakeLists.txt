# A robot control loop on the runtime controller: parameters loaded once at start-up
# (spinstrike_runtime_io, offline), then one Controller::Update per camera frame.
add_executable(control_loop_example main.cpp)
target_link_libraries(control_loop_example PRIVATE spinstrike_runtime spinstrike_runtime_io spinstrike_warnings)
