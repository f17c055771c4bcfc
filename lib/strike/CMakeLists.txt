# spinstrike_strike: the strike judge and the ideal tilt — physics + kinematics, Eigen and
# header-only Boost.Math (TOMS 748 roots, Brent minima; Debian libboost-dev). No OpenCV,
# no Ceres: a strike judge is physics.
find_package(Boost REQUIRED)
add_library(spinstrike_strike src/strike.cpp)
add_library(spinstrike::strike ALIAS spinstrike_strike)
target_include_directories(spinstrike_strike PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Boost.Math is header-only: an include path, not a link (nothing for an installed consumer to find).
target_include_directories(spinstrike_strike SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_link_libraries(spinstrike_strike PUBLIC spinstrike_physics spinstrike_kinematics spinstrike_fuzzy
  PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_strike)

