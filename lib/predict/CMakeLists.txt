add_library(spinstrike_predict src/linear.cpp src/propagate.cpp src/estimate.cpp src/predictors.cpp)
add_library(spinstrike::predict ALIAS spinstrike_predict)
target_include_directories(spinstrike_predict PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Runtime (the robot links it): Eigen only.
target_link_libraries(spinstrike_predict PUBLIC spinstrike_physics spinstrike_base Eigen3::Eigen
  PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_predict)
