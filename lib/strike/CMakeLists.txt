# spinstrike_strike: the strike judge and the ideal tilt — physics + kinematics, Eigen and
# header-only Boost.Math (TOMS 748 roots, Brent minima; Debian libboost-dev). No OpenCV,
# no Ceres: a strike judge is physics.
find_package(Boost REQUIRED)
add_library(spinstrike_strike src/strike.cpp)
add_library(spinstrike::strike ALIAS spinstrike_strike)
target_include_directories(spinstrike_strike PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_strike PUBLIC spinstrike_physics spinstrike_kinematics spinstrike_fuzzy
  PRIVATE Boost::headers spinstrike_warnings)

# spinstrike_strike_sim: strike.yml, the --params folder and the closed loop on simulated
# throws (offline: OpenCV FileStorage through io, the simulator's throws).
add_library(spinstrike_strike_sim src/strike_file.cpp src/closed_loop.cpp src/observed_features.cpp
  src/observed_predictor.cpp)
add_library(spinstrike::strike_sim ALIAS spinstrike_strike_sim)
set_property(GLOBAL APPEND PROPERTY SPINSTRIKE_APP_LIBS spinstrike_strike_sim)
target_link_libraries(spinstrike_strike_sim PUBLIC spinstrike_strike spinstrike_sim
  PRIVATE spinstrike_io spinstrike_fuzzy_io spinstrike_kinematics_io spinstrike_predict spinstrike_features
  spinstrike_dataset spinstrike_warnings)
