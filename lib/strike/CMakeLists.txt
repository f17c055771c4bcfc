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

# spinstrike_strike_sim: the closed loop on simulated throws (offline: the simulator's
# throws, the parameter folder of spinstrike_params).
add_library(spinstrike_strike_sim src/closed_loop.cpp src/observed_features.cpp
  src/observed_predictor.cpp)
add_library(spinstrike::strike_sim ALIAS spinstrike_strike_sim)
target_link_libraries(spinstrike_strike_sim PUBLIC spinstrike_strike spinstrike_sim
  PRIVATE spinstrike_io spinstrike_params spinstrike_predict spinstrike_features
  spinstrike_dataset spinstrike_warnings)
