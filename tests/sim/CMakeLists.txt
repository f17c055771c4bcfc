spinstrike_test(sim_test SOURCES scenario_test.cpp rig_test.cpp simulate_test.cpp truth_files_test.cpp
  free_running_test.cpp LIBS spinstrike_sim spinstrike_params spinstrike_triangulation opencv_calib3d)
