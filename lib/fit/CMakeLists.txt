find_package(Ceres REQUIRED)
add_library(spinstrike_fit src/linear.cpp src/regressors.cpp src/physics_fit.cpp src/bounce_fit.cpp src/spin_prior_fit.cpp
  src/report.cpp)
add_library(spinstrike::fit ALIAS spinstrike_fit)
target_include_directories(spinstrike_fit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Offline fitting: Ceres + Eigen; the files it writes are spinstrike_params'; reports through spinstrike_report.
target_link_libraries(spinstrike_fit PUBLIC spinstrike_predict spinstrike_params spinstrike_io Eigen3::Eigen
  PRIVATE Ceres::ceres spinstrike_report spinstrike_warnings)
