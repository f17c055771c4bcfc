# A project outside spinstrike that uses its installed package, as the robot's control
# program would. Configured and built by tests/package (ctest label "package").
cmake_minimum_required(VERSION 3.22)
project(spinstrike_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
# The parameter folder (spinstrike::params) and the camera side (spinstrike::vision); the
# config file finds OpenCV for them. No optimiser: tests/package checks the link line.
find_package(spinstrike REQUIRED COMPONENTS params vision)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE spinstrike::runtime spinstrike::params spinstrike::vision)
