# A project outside spinstrike that uses its installed package, as the robot's control
# program would. Configured and built by tests/package (ctest label "package").
cmake_minimum_required(VERSION 3.22)
project(spinstrike_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
# The camera side too: spinstrike::vision (the config file finds OpenCV for it).
find_package(spinstrike REQUIRED COMPONENTS vision)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE spinstrike::runtime spinstrike::vision)
