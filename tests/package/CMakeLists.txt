# Installs the project into a scratch prefix and builds tests/package/consumer against it
# with find_package(spinstrike): proves the exported package works from an install tree.
add_test(NAME Package.ConsumerProjectBuildsAgainstTheInstallTree
  COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(Package.ConsumerProjectBuildsAgainstTheInstallTree PROPERTIES LABELS package TIMEOUT 300)
