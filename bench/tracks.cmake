# The real rig study (a CLI that prints figures, not a Google Benchmark): docs/rig.md.
add_executable(real_rig_study ${CMAKE_CURRENT_SOURCE_DIR}/real_rig_study.cpp)
target_link_libraries(real_rig_study PRIVATE spinstrike_tracks spinstrike_params spinstrike_io spinstrike_warnings)
target_compile_definitions(real_rig_study PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(real_rig_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
spinstrike_bench(bench_tracks SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_tracks.cpp LIBS spinstrike_tracks)
# What is left in the real rig's residuals, and the lens refinement (a CLI too): docs/rig.md.
add_executable(rig_residual_study ${CMAKE_CURRENT_SOURCE_DIR}/rig_residual_study.cpp)
target_link_libraries(rig_residual_study PRIVATE spinstrike_tracks spinstrike_params spinstrike_io spinstrike_warnings)
target_compile_definitions(rig_residual_study PRIVATE SPINSTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(rig_residual_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
