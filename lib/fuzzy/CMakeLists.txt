# spinstrike_fuzzy: the runtime tilt controller. No dependencies beyond the C++ standard
# library and the header-only spinstrike_base, so the robot's controller links it alone.
add_library(spinstrike_fuzzy src/fuzzy.cpp src/validate.cpp)
add_library(spinstrike::fuzzy ALIAS spinstrike_fuzzy)
target_include_directories(spinstrike_fuzzy PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(spinstrike_fuzzy PUBLIC spinstrike_base PRIVATE spinstrike_warnings)

# spinstrike_fuzzy_io: offline half — the FLL/FIS exporters (fuzzy.yml itself is
# spinstrike_params'). Never linked into the runtime.
add_library(spinstrike_fuzzy_io src/export.cpp)
add_library(spinstrike::fuzzy_io ALIAS spinstrike_fuzzy_io)
target_link_libraries(spinstrike_fuzzy_io PUBLIC spinstrike_fuzzy PRIVATE spinstrike_warnings)
spinstrike_install(spinstrike_fuzzy)
