spinstrike_test(render_test SOURCES ball_test.cpp chessboard_test.cpp
  LIBS spinstrike_render opencv_imgproc opencv_imgcodecs opencv_calib3d)
spinstrike_test(render_cli_test SOURCES render_cli_test.cpp
  LIBS spinstrike_io opencv_imgcodecs opencv_videoio LABELS cli)
