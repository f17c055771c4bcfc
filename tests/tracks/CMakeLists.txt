# Tracks from free-running cameras (spinstrike_tracks): the camera log's anomalies, the
# continuous-time fit against synthetic truth (trajectories, clock offsets, extrinsics),
# camera subsets, leave-one-camera-out, and the extract-dataset front end.
spinstrike_test(tracks_test SOURCES camera_log_test.cpp track_fit_test.cpp causal_test.cpp
  ../common/allocation_counter.cpp LIBS spinstrike_tracks spinstrike_io)
spinstrike_test(tracks_cli_test SOURCES tracks_cli_test.cpp LIBS spinstrike_tracks spinstrike_params spinstrike_io LABELS cli)
