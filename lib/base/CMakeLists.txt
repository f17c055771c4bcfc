add_library(spinstrike_base INTERFACE)
add_library(spinstrike::base ALIAS spinstrike_base)
target_include_directories(spinstrike_base INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(spinstrike_base INTERFACE cxx_std_17)
spinstrike_install(spinstrike_base)
