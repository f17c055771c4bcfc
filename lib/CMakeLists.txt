# One target per concern, one folder each: lib/<concern>/ with its public header under
# lib/<concern>/include/spinstrike/. Each folder's CMakeLists.txt declares its PUBLIC and
# PRIVATE links; together they are the architecture:
#   Eigen only (the robot links these):  base, physics, features, predict, fuzzy,
#                                        kinematics, runtime
#   Eigen + header-only Boost.Math:      strike (the strike judge is physics)
#   OpenCV:                              io, vision, render, sim, dataset, report, strike_sim
#   Ceres + OpenCV (offline fitting):    calib, fit, tune
# A library that the spinstrike executable needs appends itself to the global property
# SPINSTRIKE_APP_LIBS.
file(GLOB SPINSTRIKE_LIB_DIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *)
list(SORT SPINSTRIKE_LIB_DIRS)
foreach(dir IN LISTS SPINSTRIKE_LIB_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
