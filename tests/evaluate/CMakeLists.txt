# evaluate-dataset's library: the comparison of a simulated dataset with the simulator's truth.
spinstrike_test(evaluate_test SOURCES truth_test.cpp LIBS spinstrike_evaluate spinstrike_dataset spinstrike_sim spinstrike_params)
