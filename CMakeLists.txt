cmake_minimum_required(VERSION 3.22)
project(spinstrike VERSION 0.1.0 LANGUAGES CXX)

# Build options. Everything comes from Debian packages; nothing is downloaded.
option(SPINSTRIKE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPINSTRIKE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SPINSTRIKE_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(SPINSTRIKE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SPINSTRIKE_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang++)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings for our targets only (third-party headers are SYSTEM includes).
add_library(spinstrike_warnings INTERFACE)
target_compile_options(spinstrike_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wno-deprecated-enum-enum-conversion)
if(SPINSTRIKE_WERROR)
  target_compile_options(spinstrike_warnings INTERFACE -Werror)
endif()
if(SPINSTRIKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPINSTRIKE_FUZZ)
  # Coverage instrumentation of every library the fuzzers call: without it libFuzzer only
  # sees the harness' own edges and mutates blindly.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(CLI11 REQUIRED)

include(cmake/SpinstrikeInstall.cmake)
add_subdirectory(lib)
add_subdirectory(apps)

# Installed package (cmake --install): headers, the exported targets and the config file.
include(CMakePackageConfigHelpers)
install(TARGETS spinstrike RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The shipped configs (defaults of the commands, the paper's regressors, scenarios), found by
# an installed spinstrike beside its bin/ (apps/spinstrike/cli.hpp ShippedConfigDir).
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/spinstrike/configs FILES_MATCHING PATTERN "*.yml")
# Static libraries list their PRIVATE links in the export (as link-only); the warning
# flags target carries nothing a consumer links, so it is exported as it is.
install(TARGETS spinstrike_warnings EXPORT spinstrikeTargets)
install(EXPORT spinstrikeTargets NAMESPACE spinstrike:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spinstrike)
configure_package_config_file(cmake/spinstrikeConfig.cmake.in ${PROJECT_BINARY_DIR}/spinstrikeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spinstrike)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/spinstrikeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/spinstrikeConfig.cmake ${PROJECT_BINARY_DIR}/spinstrikeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spinstrike)

if(SPINSTRIKE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPINSTRIKE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
