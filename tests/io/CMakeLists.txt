spinstrike_test(io_test SOURCES csv_test.cpp dataset_test.cpp params_test.cpp LIBS spinstrike_io)
