# spinstrike_practice: simulate --strike --practice-rounds — the robot's practice in the
# simulator: strike a round of serves, learn the tilt sets from the round's outcomes
# (tune-fuzzy --strikes), strike again; each round's sets judged on fresh serves. Offline:
# the closed loop, the strike learning (Ceres) and the report.
add_library(spinstrike_practice src/practice.cpp)
add_library(spinstrike::practice ALIAS spinstrike_practice)
target_include_directories(spinstrike_practice PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_practice PUBLIC spinstrike_closed_loop spinstrike_tune spinstrike_sim spinstrike_params
  PRIVATE spinstrike_io spinstrike_report spinstrike_warnings)
