# Every parameter file and the parameter folder (spinstrike_params): round trips, the
# shipped configs, and each kind of bad file one error naming the file and the key.
spinstrike_test(params_test SOURCES stereo_file_test.cpp regressors_file_test.cpp fuzzy_file_test.cpp
  robot_file_test.cpp strike_file_test.cpp folder_test.cpp rig_file_test.cpp import_rig_test.cpp practice_file_test.cpp LIBS spinstrike_params spinstrike_rig_import)
