# Runs COMMAND with ARGS (a ;-list) and fails unless it exits with exactly EXPECTED.
execute_process(COMMAND ${COMMAND} ${ARGS} RESULT_VARIABLE code OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT code STREQUAL "${EXPECTED}")
  message(FATAL_ERROR "${COMMAND} exited with '${code}', expected ${EXPECTED}\n${out}\n${err}")
endif()
