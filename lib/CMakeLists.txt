# One target per concern; the link lists below are the architecture.
#   spinstrike_base     header-only: Result/Error, units, table frame constants   (no deps)
#   spinstrike_physics  ball flight, table bounce, racket impact                  (Eigen only)
#   spinstrike_io       CSV logs, parameter files, atomic writes                  (OpenCV core)
#   spinstrike_sim      the simulator: launcher, flight events, stereo rig, logs  (physics, io, OpenCV)
add_subdirectory(base)
add_subdirectory(physics)
add_subdirectory(io)
add_subdirectory(sim)
