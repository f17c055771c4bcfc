spinstrike_test(vision_test SOURCES detector_test.cpp tracker_test.cpp config_test.cpp allocation_test.cpp background_test.cpp
  LIBS spinstrike_vision spinstrike_io opencv_imgproc)
# The detector on frames of the real renderer against the projected simulator truth.
spinstrike_test(vision_rendered_test SOURCES rendered_test.cpp
  LIBS spinstrike_vision spinstrike_render spinstrike_sim)
