# The controller is Eigen-only; the tests load its parameters with the offline loaders.
spinstrike_test(runtime_test SOURCES controller_test.cpp replay_test.cpp replay_cli_test.cpp camera_replay_test.cpp
  ../common/allocation_counter.cpp
  LIBS spinstrike_evaluate spinstrike_closed_loop spinstrike_params spinstrike_sim spinstrike_tracks)
# The one decision path on 500 held-out serves with fitted regressors (docs/runtime.md): slow.
spinstrike_test(one_path_evidence_test SOURCES one_path_evidence_test.cpp
  LIBS spinstrike_evaluate spinstrike_closed_loop spinstrike_fit spinstrike_params spinstrike_sim LABELS slow)
