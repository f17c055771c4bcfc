spinstrike_test(stereo_test SOURCES stereo_test.cpp LIBS spinstrike_params spinstrike_sim opencv_calib3d)
# The fixed-size triangulation against the OpenCV functions it replaced (the previous
# implementation kept here as the reference), and its allocation count.
spinstrike_test(stereo_opencv_test SOURCES stereo_opencv_test.cpp ../common/allocation_counter.cpp
  LIBS spinstrike_params spinstrike_sim opencv_calib3d)
