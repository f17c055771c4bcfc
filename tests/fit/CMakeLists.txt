spinstrike_test(fit_test SOURCES linear_fit_test.cpp files_test.cpp regressors_test.cpp physics_fit_test.cpp
  LIBS spinstrike_fit spinstrike_test_fixtures)
spinstrike_test(fit_cli_test SOURCES fit_cli_test.cpp LIBS spinstrike_fit spinstrike_test_fixtures LABELS cli)
spinstrike_test(fit_accuracy_test SOURCES accuracy_test.cpp LIBS spinstrike_fit spinstrike_test_fixtures LABELS slow)
