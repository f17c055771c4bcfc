spinstrike_test(calib_test SOURCES model_test.cpp synthetic_test.cpp pair_checks_test.cpp opencv_samples_test.cpp
  LIBS spinstrike_calib opencv_calib3d opencv_imgproc)
spinstrike_test(calib_cli_test SOURCES stereo_calibrate_cli_test.cpp
  LIBS spinstrike_io opencv_imgcodecs opencv_imgproc LABELS cli)
