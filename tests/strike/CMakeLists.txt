spinstrike_test(strike_test SOURCES judge_test.cpp ideal_tilt_test.cpp
  LIBS spinstrike_strike spinstrike_sim spinstrike_params)
spinstrike_test(closed_loop_test SOURCES closed_loop_test.cpp
  LIBS spinstrike_closed_loop spinstrike_sim spinstrike_io spinstrike_fuzzy_io spinstrike_params)
spinstrike_test(strike_cli_test SOURCES strike_cli_test.cpp LIBS spinstrike_io LABELS cli)
spinstrike_test(wired_cli_test SOURCES wired_cli_test.cpp LIBS spinstrike_io LABELS cli)
spinstrike_test(practice_cli_test SOURCES practice_cli_test.cpp LIBS spinstrike_io spinstrike_params LABELS cli)
