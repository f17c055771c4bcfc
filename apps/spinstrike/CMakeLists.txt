# The `spinstrike` executable: thin front ends, one file per subcommand (cmd_*.cpp), each
# registering itself with cli::CommandRegistry. Links every library that appended itself
# to SPINSTRIKE_APP_LIBS.
file(GLOB SPINSTRIKE_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(spinstrike main.cpp cli.cpp ${SPINSTRIKE_CMD_SOURCES})
get_property(SPINSTRIKE_APP_LIBS GLOBAL PROPERTY SPINSTRIKE_APP_LIBS)
target_link_libraries(spinstrike PRIVATE ${SPINSTRIKE_APP_LIBS} CLI11::CLI11 spinstrike_warnings)
target_compile_definitions(spinstrike PRIVATE SPINSTRIKE_VERSION="${PROJECT_VERSION}")
