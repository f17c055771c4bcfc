find_package(GTest REQUIRED)
include(GoogleTest)

# spinstrike_test(NAME SOURCES... LIBS ...): one GoogleTest binary, tests discovered by ctest.
function(spinstrike_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main spinstrike_warnings)
  target_compile_definitions(${name} PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SPINSTRIKE_BINARY="$<TARGET_FILE:spinstrike>")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

spinstrike_test(physics_test SOURCES physics/physics_test.cpp physics/flight_path_test.cpp LIBS spinstrike_physics)
spinstrike_test(io_test SOURCES io/csv_test.cpp io/params_test.cpp LIBS spinstrike_io)
spinstrike_test(sim_test SOURCES sim/scenario_test.cpp sim/rig_test.cpp sim/simulate_test.cpp
  LIBS spinstrike_sim opencv_calib3d)
spinstrike_test(cli_test SOURCES cli/cli_test.cpp LIBS spinstrike_io LABELS "cli")
add_dependencies(cli_test spinstrike)
