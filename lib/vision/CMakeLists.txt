add_library(spinstrike_vision src/background.cpp src/config.cpp src/detector.cpp src/tracker.cpp)
add_library(spinstrike::vision ALIAS spinstrike_vision)
target_include_directories(spinstrike_vision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# OpenCV core + imgproc only (the runtime controller may link it); io for the config file.
target_link_libraries(spinstrike_vision PUBLIC spinstrike_base opencv_core
  PRIVATE spinstrike_io opencv_imgproc spinstrike_warnings)
# Exported with the runtime (cmake/SpinstrikeInstall.cmake): vision, and io which its
# static library links privately (the export lists it as link-only).
spinstrike_install(spinstrike_io)
spinstrike_install(spinstrike_vision)
