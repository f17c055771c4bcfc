find_package(benchmark REQUIRED)
add_executable(bench_simulate bench_simulate.cpp)
target_link_libraries(bench_simulate PRIVATE spinstrike_sim benchmark::benchmark spinstrike_warnings)
target_compile_definitions(bench_simulate PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
