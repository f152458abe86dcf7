# SPDX-License-Identifier: MIT
# Runs the pipeline image in gpsim with the script pic18_pipeline_tool writes (it feeds the samples and logs the
# harness's writes to g_mark and g_out with the cycle counter), then hands the log to the checker.
#   cmake -DGPSIM=... -DTOOL=pic18_pipeline_tool -DPART=p18f4620 -DCOD=x.cod -DMAP=x.map -DLOG=run.log
#         [-DBENCH=1 | -DFLOAT_OF=<the fixed-point run's log>] -P run_gpsim.cmake
set(script ${LOG}.stc)
file(REMOVE ${LOG})
execute_process(COMMAND ${TOOL} script ${MAP} ${COD} ${LOG} ${script} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pic18_pipeline_tool could not write the gpsim script")
endif()
set(END _pic18_end)
execute_process(COMMAND ${GPSIM} -i -p ${PART} -c ${script} INPUT_FILE /dev/null RESULT_VARIABLE rc
                OUTPUT_FILE ${LOG}.out ERROR_FILE ${LOG}.out TIMEOUT 900)
file(STRINGS ${LOG}.out hit REGEX "Hit a Breakpoint")
if(NOT hit)
  message(FATAL_ERROR "gpsim did not reach ${END} in ${COD} (exit ${rc}); its output: ${LOG}.out")
endif()
set(bench)
if(BENCH)
  set(bench --bench ${MAP})
endif()
if(FLOAT_OF)  # the float image: its cycles beside the fixed-point run's log FLOAT_OF
  execute_process(COMMAND ${TOOL} float ${LOG} ${FLOAT_OF} RESULT_VARIABLE rc)
else()
  execute_process(COMMAND ${TOOL} check ${LOG} ${bench} RESULT_VARIABLE rc)
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the check of ${LOG} failed (exit ${rc})")
endif()
