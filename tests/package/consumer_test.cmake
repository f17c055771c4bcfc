# cmake -P script: install, configure and build the consumer against the install tree, check
# that its link line holds no optimiser (the robot's program must not link Ceres), and run it
# on a parameter folder made of the installed configs (share/spinstrike/configs).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
file(READ ${WORK_DIR}/build/CMakeFiles/consumer.dir/link.txt link_line)
string(STRIP "${link_line}" link_line)
message(STATUS "consumer link line: ${link_line}")
foreach(forbidden ceres glog gflags cholmod plplot opencv_videoio opencv_highgui)
  string(FIND "${link_line}" "${forbidden}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the consumer links ${forbidden}: ${link_line}")
  endif()
endforeach()
# The installed executable finds its shipped defaults in the install tree, from any folder.
execute_process(COMMAND ${WORK_DIR}/prefix/bin/spinstrike --version WORKING_DIRECTORY ${WORK_DIR}
                OUTPUT_VARIABLE version RESULT_VARIABLE rc)
string(FIND "${version}" "shipped configs: ${WORK_DIR}/prefix/share/spinstrike/configs" at)
if(NOT rc EQUAL 0 OR at EQUAL -1)
  message(FATAL_ERROR "the installed spinstrike does not find its installed configs: ${version}")
endif()
# A parameter folder from the installed configs, as a robot's installation would make one.
set(configs ${WORK_DIR}/prefix/share/spinstrike/configs)
file(MAKE_DIRECTORY ${WORK_DIR}/params)
file(COPY_FILE ${configs}/paper-regressors.yml ${WORK_DIR}/params/regressors.yml)
file(COPY_FILE ${configs}/fuzzy-default.yml ${WORK_DIR}/params/fuzzy.yml)
file(COPY_FILE ${configs}/robot.yml ${WORK_DIR}/params/robot.yml)
execute_process(COMMAND ${WORK_DIR}/build/consumer ${WORK_DIR}/params RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer failed (${rc})")
endif()
