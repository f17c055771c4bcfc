spinstrike_test(cli_test SOURCES cli_test.cpp LIBS spinstrike_io LABELS cli)
