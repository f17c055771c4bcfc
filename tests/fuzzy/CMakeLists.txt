# fuzzylite (Debian libfuzzylite-dev) is a test oracle only: linked here and into the
# benchmark, never into a product target.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

spinstrike_test(fuzzy_test SOURCES rules_test.cpp controller_test.cpp
  LIBS spinstrike_fuzzy spinstrike_params)
spinstrike_test(fuzzylite_test SOURCES fuzzylite_test.cpp
  LIBS spinstrike_fuzzy spinstrike_fuzzy_io spinstrike_params PkgConfig::FUZZYLITE)
spinstrike_test(fuzzy_cli_test SOURCES fuzzy_cli_test.cpp
  LIBS spinstrike_fuzzy spinstrike_fuzzy_io spinstrike_params spinstrike_test_fixtures PkgConfig::FUZZYLITE LABELS cli)
