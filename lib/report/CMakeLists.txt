# Markdown reports and PNG plots (PLplot, Debian libplplot-dev + plplot-driver-cairo).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(spinstrike_report src/markdown.cpp src/plot.cpp)
add_library(spinstrike::report ALIAS spinstrike_report)
target_include_directories(spinstrike_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_report PUBLIC spinstrike_base PRIVATE spinstrike_io PkgConfig::PLPLOT
  spinstrike_warnings)
