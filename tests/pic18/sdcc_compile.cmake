# SPDX-License-Identifier: MIT
# One SDCC compile that must print nothing: any warning (SDCC's or gpasm's) fails the build.
#   cmake -DSDCC=... -DSRC=f.c -DOUT=f.o "-DFLAGS=a|b|c" -P sdcc_compile.cmake
string(REPLACE "|" ";" FLAGS "${FLAGS}")
execute_process(COMMAND ${SDCC} ${FLAGS} -c ${SRC} -o ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdcc failed on ${SRC}:\n${out}")
endif()
string(STRIP "${out}" out)
if(NOT out STREQUAL "")
  file(REMOVE ${OUT})
  message(FATAL_ERROR "sdcc printed warnings for ${SRC} (the on-chip code must compile cleanly):\n${out}")
endif()
