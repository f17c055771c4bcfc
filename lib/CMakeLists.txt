# One target per concern, one folder each: lib/<concern>/ with its public header under
# lib/<concern>/include/spinstrike/. Each folder's CMakeLists.txt declares its PUBLIC and
# PRIVATE links; together they are the architecture:
#   Eigen only (the robot links these):  base, physics, features, predict, fuzzy,
#                                        kinematics, triangulation, runtime
#   Eigen + header-only Boost.Math:      strike (the strike judge is physics)
#   OpenCV core (parameter files):       io, params (installed with the runtime)
#   OpenCV (offline):                    vision, render, sim, dataset, report, evaluate,
#                                        closed_loop, fuzzy_io
#   Ceres + OpenCV (offline, practice):  practice (closed_loop + tune)
#   OpenCV + yaml-cpp (offline):         rig_import (other tools' calibrations)
#   Ceres + OpenCV (offline fitting):    calib, fit, tune, tracks (free-running cameras)
# The executables list what they link in apps/*/CMakeLists.txt.
file(GLOB SPINSTRIKE_LIB_DIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *)
list(SORT SPINSTRIKE_LIB_DIRS)
foreach(dir IN LISTS SPINSTRIKE_LIB_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
