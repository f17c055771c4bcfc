spinstrike_test(dataset_test SOURCES extract_test.cpp real_flights_test.cpp bad_input_test.cpp
  LIBS spinstrike_dataset spinstrike_sim)
# Rendered stereo video: one throw in the default suite, four (and the image-folder run) as slow.
spinstrike_test(dataset_video_test SOURCES video_test.cpp
  LIBS spinstrike_vision spinstrike_io opencv_videoio opencv_imgcodecs opencv_imgproc LABELS cli)
target_compile_definitions(dataset_video_test PRIVATE SPINSTRIKE_VIDEO_THROWS=1)
spinstrike_test(dataset_video_slow_test SOURCES video_test.cpp
  LIBS spinstrike_vision spinstrike_io opencv_videoio opencv_imgcodecs opencv_imgproc LABELS slow)
target_compile_definitions(dataset_video_slow_test PRIVATE SPINSTRIKE_VIDEO_THROWS=4)
