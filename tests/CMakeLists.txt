find_package(GTest REQUIRED)
# OFF lets a build of selected test binaries (the sanitizer stage of scripts/test.sh) skip
# the executable and the libraries only it needs.
option(SPINSTRIKE_TESTS_NEED_APP "Test binaries depend on the spinstrike executable" ON)
include(GoogleTest)

# spinstrike_test(NAME SOURCES ... LIBS ... [LABELS ...]): one GoogleTest binary per
# concern; every TEST becomes a ctest test with the given labels (default "unit").
# Labels: unit, cli (runs the executable), slow (opt-in: SPINSTRIKE_TEST_LABELS=slow).
function(spinstrike_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main spinstrike_warnings)
  target_compile_definitions(${name} PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SPINSTRIKE_BINARY="$<TARGET_FILE:spinstrike>")
  if(SPINSTRIKE_TESTS_NEED_APP)
    add_dependencies(${name} spinstrike)  # tests that run the executable find it built
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# One folder per library (tests/<concern>/CMakeLists.txt).
file(GLOB SPINSTRIKE_TEST_DIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *)
list(SORT SPINSTRIKE_TEST_DIRS)
foreach(dir IN LISTS SPINSTRIKE_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
