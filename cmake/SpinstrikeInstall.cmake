# spinstrike_install(TARGET): installs a library target, its public headers
# (lib/<concern>/include/spinstrike/*) and adds it to the exported package, so that
#   find_package(spinstrike) + target_link_libraries(app spinstrike::<name>)
# works from the install tree. <name> is the target without the "spinstrike_" prefix.
include(GNUInstallDirs)
function(spinstrike_install target)
  string(REPLACE "spinstrike_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT spinstrikeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  get_target_property(dir ${target} SOURCE_DIR)
  if(EXISTS ${dir}/include/spinstrike)
    install(DIRECTORY ${dir}/include/spinstrike DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# Besides the runtime targets the package holds spinstrike::params (every parameter file and
# the parameter folder; lib/params) and the camera side, spinstrike::vision (ball detector
# and ROI tracker), both on spinstrike::io, the FileStorage layer (lib/vision/CMakeLists.txt
# installs io and vision). The config file finds OpenCV for them (cmake/spinstrikeConfig.cmake.in).
