spinstrike_test(kinematics_test SOURCES kinematics_test.cpp
  LIBS spinstrike_kinematics spinstrike_params)
# Counts operator new in its own binary: the runtime targets only, plus their loaders.
spinstrike_test(realtime_test SOURCES realtime_test.cpp
  LIBS spinstrike_fuzzy spinstrike_fuzzy_io spinstrike_kinematics spinstrike_params)
