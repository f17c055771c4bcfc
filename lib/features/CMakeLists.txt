# Point-11 features and the spin classifier: the one code path shared by extraction and
# the robot's runtime controller. Runtime-safe: Eigen only.
add_library(spinstrike_features src/features.cpp)
add_library(spinstrike::features ALIAS spinstrike_features)
target_include_directories(spinstrike_features PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_features PUBLIC spinstrike_base Eigen3::Eigen PRIVATE spinstrike_warnings)
# The fit's RK4 lanes (src/rk4_lanes.hpp): sqrt needs no errno (nothing reads it; the result
# is IEEE sqrt either way), and on x86-64 an AVX2 build (no FMA, so the same bits) chosen
# at run time when the CPU has it.
set_source_files_properties(src/features.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(spinstrike_features PRIVATE src/rk4_lanes_avx2.cpp)
  set_source_files_properties(src/rk4_lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-fno-math-errno")
endif()
spinstrike_install(spinstrike_features)
