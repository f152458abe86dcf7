# SPDX-License-Identifier: MIT
# The firmware built with a calibration header (Makefile.xc8 CALIB=..., docs/calibration.md section 7):
# the example calibration file of docs/calibration.md, through `drtool calibrate --emit-header`, then
# firmware/app/fw_app.c compiled with -DFW_CALIBRATION_HEADER against the PIC18F87J11 register map.
#   cmake -DDRTOOL=... -DOUT=<scratch dir> -DCC=... -DSHIM=... -DGEN=... -DSRC=<project dir> -P calibrated_app.cmake
cmake_minimum_required(VERSION 3.25)
file(READ ${SRC}/docs/calibration.md page)
string(REGEX MATCH "```\n(# format=dr_calib_v1\n[^`]*)```" _ "${page}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "no '# format=dr_calib_v1' example block in docs/calibration.md")
endif()
set(dir ${OUT}/calibrated-app)
file(MAKE_DIRECTORY ${dir})
file(WRITE ${dir}/example_cal.txt "${CMAKE_MATCH_1}")
execute_process(COMMAND ${DRTOOL} calibrate --calib ${dir}/example_cal.txt --emit-header ${dir}/robot_cal.h
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "drtool calibrate --emit-header failed (${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DCC=${CC} -DSHIM=${SHIM} -DGEN=${GEN} -DSRC=${SRC}
                        -DFILES=${SRC}/firmware/app/fw_app.c "-DDEFS=FW_CALIBRATION_HEADER=<robot_cal.h>"
                        -DEXTRA_INCS=${dir} -P ${SRC}/tests/pic18_regcheck/regcheck.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fw_app.c does not compile with the calibration header")
endif()
file(READ ${dir}/robot_cal.h hdr)
if(NOT hdr MATCHES "#define DR_CALIB_PARAMS_INIT")
  message(FATAL_ERROR "the generated header has no DR_CALIB_PARAMS_INIT")
endif()
message("fw_app.c compiles with the header drtool wrote from docs/calibration.md's example")
