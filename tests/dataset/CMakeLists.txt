spinstrike_test(dataset_test SOURCES extract_test.cpp real_flights_test.cpp bad_input_test.cpp
  LIBS spinstrike_dataset spinstrike_sim)
