# Script mode: install -> configure a consumer project -> build -> run.
#   BINARY_DIR       the build tree to install
#   CONSUMER_SOURCE  the consumer project (find_package(rendezvous))
#   WORK_DIR         scratch: prefix/, build/
#   GENERATOR
#   EXECUTABLE       the consumer's program (a target name)
#   RUN_ARGS         ';'-separated arguments (it runs in WORK_DIR)
#   EXPECT           a regex its stdout must match
#   EXPECT_FILES     ';'-separated files the run must have written
#   VALIDATE         optional: a scenario file the run wrote, for `rendezvous validate`
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${WORK_DIR}/build
                        -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer configure failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer build failed (${rc})")
endif()
execute_process(COMMAND ${WORK_DIR}/build/${EXECUTABLE} ${RUN_ARGS}
                WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${EXECUTABLE} printed: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXECUTABLE} failed (${rc})")
endif()
if(NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "${EXECUTABLE}: output does not match '${EXPECT}'")
endif()
foreach(f ${EXPECT_FILES})
  if(NOT EXISTS ${WORK_DIR}/${f})
    message(FATAL_ERROR "${EXECUTABLE} did not write ${f}")
  endif()
endforeach()
# VALIDATE: a scenario file the run wrote, checked by the installed `rendezvous validate`.
if(VALIDATE)
  execute_process(COMMAND ${prefix}/bin/rendezvous validate ${VALIDATE}
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  message(STATUS "rendezvous validate ${VALIDATE}: ${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed rendezvous rejects ${VALIDATE} (${rc})")
  endif()
endif()
