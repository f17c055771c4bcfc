# Point-11 features and the spin classifier: the one code path shared by extraction and
# the robot's runtime controller. Runtime-safe: Eigen only.
add_library(spinstrike_features src/features.cpp)
add_library(spinstrike::features ALIAS spinstrike_features)
set_property(GLOBAL APPEND PROPERTY SPINSTRIKE_APP_LIBS spinstrike_features)
target_include_directories(spinstrike_features PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_features PUBLIC spinstrike_base Eigen3::Eigen PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_features)
