spinstrike_test(tune_test SOURCES tune_test.cpp
  LIBS spinstrike_tune spinstrike_closed_loop spinstrike_sim spinstrike_io spinstrike_fuzzy_io spinstrike_params)
spinstrike_test(tune_cli_test SOURCES tune_cli_test.cpp
  LIBS spinstrike_tune spinstrike_closed_loop spinstrike_sim spinstrike_io spinstrike_fuzzy_io spinstrike_test_fixtures
  LABELS cli)
# The Table 5 analogue of docs/strike.md: 300 + 300 simulated throws, default and tuned sets.
spinstrike_test(tune_table5_test SOURCES table5_test.cpp
  LIBS spinstrike_tune spinstrike_closed_loop spinstrike_sim spinstrike_io spinstrike_fuzzy_io spinstrike_params
  LABELS slow)
# tune-fuzzy --strikes: verdicts from known windows learned back; strike logs read or refused.
spinstrike_test(strike_learning_test SOURCES strike_learning_test.cpp
  LIBS spinstrike_tune spinstrike_sim spinstrike_params)
