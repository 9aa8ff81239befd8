# ctest helper: runs COMMAND (a ;-list: the driver and its arguments) and checks its exit status
# is STATUS and, if given, that stdout + stderr match EXPECT and that FILE (e.g. an input the
# command was told to overwrite) still holds what it held before the run.
if(DEFINED FILE)
  file(READ ${FILE} before)
endif()
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${STATUS}")
  message(FATAL_ERROR "${COMMAND}: expected exit status ${STATUS}, got ${rc}\nstdout: ${out}\n"
                      "stderr: ${err}")
endif()
if(DEFINED EXPECT AND NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "output does not match '${EXPECT}':\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED FILE)
  file(READ ${FILE} after)
  if(NOT before STREQUAL after)
    message(FATAL_ERROR "${FILE} was changed by the run")
  endif()
endif()
message(STATUS "ok (exit ${rc}): ${err}")
