find_package(benchmark REQUIRED)

# spinstrike_bench(NAME SOURCES ... LIBS ...): a Google Benchmark program build/bench/NAME.
function(spinstrike_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark spinstrike_warnings)
  target_compile_definitions(${name} PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

# One file of benchmarks per concern: bench/<concern>.cmake declares its programs.
file(GLOB SPINSTRIKE_BENCH_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT SPINSTRIKE_BENCH_FRAGMENTS)
foreach(fragment IN LISTS SPINSTRIKE_BENCH_FRAGMENTS)
  include(${fragment})
endforeach()
