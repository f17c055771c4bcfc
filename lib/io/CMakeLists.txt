add_library(spinstrike_io src/csv.cpp src/dataset.cpp src/files.cpp src/params.cpp)
add_library(spinstrike::io ALIAS spinstrike_io)
target_include_directories(spinstrike_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# fast-cpp-csv-parser (Debian libfccp-dev) is header-only.
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)
target_include_directories(spinstrike_io SYSTEM PRIVATE ${FCCP_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_compile_definitions(spinstrike_io PRIVATE SPINSTRIKE_VERSION="${PROJECT_VERSION}")
target_link_libraries(spinstrike_io PUBLIC spinstrike_base opencv_core Eigen3::Eigen
  PRIVATE Threads::Threads spinstrike_warnings)
# fccp's strncpy of file names trips GCC's post-inlining truncation check.
set_source_files_properties(src/csv.cpp PROPERTIES COMPILE_OPTIONS "-Wno-stringop-truncation")
