# The `spinstrike` executable: thin front ends, one file per subcommand (cmd_*.cpp).
add_executable(spinstrike main.cpp cli.cpp cmd_simulate.cpp)
target_link_libraries(spinstrike PRIVATE spinstrike_sim spinstrike_io CLI11::CLI11 spinstrike_warnings)
target_compile_definitions(spinstrike PRIVATE SPINSTRIKE_VERSION="${PROJECT_VERSION}")
