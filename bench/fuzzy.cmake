# The tilt controller vs fuzzylite (test oracle only; linked here and in tests/fuzzy).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
spinstrike_bench(bench_fuzzy SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_fuzzy.cpp
  LIBS spinstrike_fuzzy spinstrike_fuzzy_io spinstrike_params PkgConfig::FUZZYLITE)
