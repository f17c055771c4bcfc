add_library(spinstrike_physics src/physics.cpp src/flight_path.cpp)
add_library(spinstrike::physics ALIAS spinstrike_physics)
target_include_directories(spinstrike_physics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Runtime-safe: Eigen only.
target_link_libraries(spinstrike_physics PUBLIC spinstrike_base Eigen3::Eigen PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_physics)
