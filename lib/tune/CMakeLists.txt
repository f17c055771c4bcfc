# spinstrike_tune: tune-fuzzy — ideal tilts from the strike judge and the Ceres fit of the
# membership sets; its report (offline: Ceres, OpenCV through io, PLplot through report).
find_package(Ceres REQUIRED)
add_library(spinstrike_tune src/tune.cpp src/tune_report.cpp src/strike_learning.cpp)
add_library(spinstrike::tune ALIAS spinstrike_tune)
target_include_directories(spinstrike_tune PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_tune PUBLIC spinstrike_strike spinstrike_params spinstrike_io
  PRIVATE Ceres::ceres spinstrike_sim spinstrike_report spinstrike_warnings)
