spinstrike_test(vision_test SOURCES detector_test.cpp tracker_test.cpp config_test.cpp allocation_test.cpp
  LIBS spinstrike_vision spinstrike_io opencv_imgproc)
