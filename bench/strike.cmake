# The strike judge: one judgement (contact search + impact + return flight) and one
# ideal-tilt search.
spinstrike_bench(bench_strike SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_strike.cpp
  LIBS spinstrike_strike spinstrike_sim spinstrike_params)
