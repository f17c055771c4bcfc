# The controller is Eigen-only; the tests load its parameters with the offline loaders.
spinstrike_test(runtime_test SOURCES controller_test.cpp load_test.cpp replay_test.cpp replay_cli_test.cpp
  LIBS spinstrike_runtime_io spinstrike_fit spinstrike_fuzzy_io spinstrike_kinematics_io spinstrike_sim spinstrike_stereo)
