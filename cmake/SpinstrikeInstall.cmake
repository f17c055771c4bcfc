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

# The camera side of the package is spinstrike::vision (ball detector and ROI tracker) and
# spinstrike::io, the parameter-file reader vision loads its config with: a link-only
# dependency of the static vision library, so it is exported too (lib/vision/CMakeLists.txt
# installs both). The config file finds OpenCV for them (cmake/spinstrikeConfig.cmake.in).
