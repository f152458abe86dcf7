# SPDX-License-Identifier: MIT
# Makefile.xc8's rebuild rule, with a stand-in for xc8-cc (a shell script that logs its call and writes the
# elf and the hex): the hex is rebuilt when a header, CALIB's header, DEFS or OPT changes, and only then; a dry
# run changes nothing. The Makefile and the PIC18 sources are copied to a scratch tree (headers are touched there).
#   cmake -DMAKE=... -DSRC=<project dir> -DOUT=<scratch dir> -P xc8_rebuilds.cmake
cmake_minimum_required(VERSION 3.25)
set(root ${OUT}/xc8-rebuilds)
set(tree ${root}/tree)
file(REMOVE_RECURSE ${root})
file(MAKE_DIRECTORY ${tree})
file(COPY ${SRC}/Makefile.xc8 ${SRC}/dead_reckoning ${SRC}/hal ${SRC}/firmware DESTINATION ${tree})
set(log ${root}/calls.log)
file(WRITE ${log} "")
file(WRITE ${root}/fake-xc8-cc
  "#!/bin/sh\n"
  "# xc8-cc stand-in: logs the call, writes -o FILE and the hex beside it\n"
  "printf '%s\\n' \"$*\" >> '${log}'\n"
  "out=\nwhile [ $# -gt 0 ]; do if [ \"$1\" = -o ]; then out=$2; fi; shift; done\n"
  "[ -n \"$out\" ] || exit 2\n"
  ": > \"$out\" && : > \"\${out%.elf}.hex\"\n")
file(CHMOD ${root}/fake-xc8-cc PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
set(build ${root}/build)
set(cal ${root}/cal/robot_cal.h)
file(WRITE ${cal} "/* rebuild test */\n")

# Timestamps from the clock's coarse ticks could tie within a test: before each build every input is set to 2017
# and the outputs to 2020, and then the files a case changes are touched (now), so that they are newer than the hex
# and nothing else is.
file(GLOB_RECURSE inputs ${tree}/*)
macro(age_files)
  execute_process(COMMAND touch -d @1500000000 ${inputs} ${cal} RESULT_VARIABLE rc)
  file(GLOB outputs ${build}/*)
  if(outputs)
    execute_process(COMMAND touch -d @1600000000 ${outputs} RESULT_VARIABLE rc2)
  else()
    set(rc2 0)
  endif()
  if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0)
    message(FATAL_ERROR "touch failed (${rc}, ${rc2})")
  endif()
endmacro()
age_files()

set(calls 0)
# make_all(<what> <compiles: 0|1> [make arguments...])
function(make_all what expect)
  execute_process(COMMAND ${MAKE} --no-print-directory -f Makefile.xc8 all XC8_CC=${root}/fake-xc8-cc
                          BUILD_DIR=${build} ${ARGN}
                  WORKING_DIRECTORY ${tree} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: make failed (${rc}):\n${out}\n${err}")
  endif()
  file(STRINGS ${log} lines)
  list(LENGTH lines n)
  math(EXPR compiled "${n} - ${calls}")
  if(NOT compiled EQUAL expect)
    message(FATAL_ERROR "${what}: xc8-cc ran ${compiled} times, expected ${expect}:\n${out}\n${err}")
  endif()
  set(calls ${n} PARENT_SCOPE)
  age_files()
  message("${what}: xc8-cc ran ${compiled} times, as expected")
endfunction()

make_all("first build" 1)
make_all("nothing changed" 0)
execute_process(COMMAND touch ${tree}/dead_reckoning/dr_fixed.h)
make_all("a core header touched" 1)
file(GLOB fw_headers ${tree}/firmware/*/*.h)
list(GET fw_headers 0 fw_header)
execute_process(COMMAND touch ${fw_header})
make_all("a firmware header touched" 1)
make_all("DEFS set" 1 "DEFS=-DFW_MOUSE_CPI=800")
make_all("the same DEFS" 0 "DEFS=-DFW_MOUSE_CPI=800")
# A dry run with other settings changes nothing: the next real build with the old settings does not compile.
execute_process(COMMAND ${MAKE} --no-print-directory -n -f Makefile.xc8 all XC8_CC=${root}/fake-xc8-cc
                        BUILD_DIR=${build} "DEFS=-DFW_MOUSE_CPI=1600"
                WORKING_DIRECTORY ${tree} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "fake-xc8-cc")
  message(FATAL_ERROR "the dry run with other DEFS failed or shows no compile (${rc}):\n${out}")
endif()
make_all("the same DEFS after a dry run with others" 0 "DEFS=-DFW_MOUSE_CPI=800")
make_all("DEFS removed" 1)
make_all("OPT changed" 1 "OPT=-O1")
make_all("CALIB set" 1 "OPT=-O1" "CALIB=${cal}")
make_all("the same CALIB" 0 "OPT=-O1" "CALIB=${cal}")
execute_process(COMMAND touch ${cal})
make_all("CALIB's header changed" 1 "OPT=-O1" "CALIB=${cal}")
make_all("DFP set" 1 "OPT=-O1" "CALIB=${cal}" "DFP=/opt/test-dfp/xc8")
execute_process(COMMAND touch ${tree}/Makefile.xc8)
make_all("the Makefile edited" 1 "OPT=-O1" "CALIB=${cal}" "DFP=/opt/test-dfp/xc8")
file(GLOB fw_sources ${tree}/firmware/*/*.c)
list(FILTER fw_sources EXCLUDE REGEX "host|main_pic18")
list(GET fw_sources 0 gone)
file(RENAME ${gone} ${gone}.away)
# The sources are listed by name: a listed source that is missing stops the build, naming it.
file(RELATIVE_PATH gone_rel ${tree} ${gone})
execute_process(COMMAND ${MAKE} --no-print-directory -f Makefile.xc8 all XC8_CC=${root}/fake-xc8-cc BUILD_DIR=${build}
                        "OPT=-O1" "CALIB=${cal}" "DFP=/opt/test-dfp/xc8"
                WORKING_DIRECTORY ${tree} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "${gone_rel}")
  message(FATAL_ERROR "a listed source missing: make should fail naming ${gone_rel} (exit ${rc}):\n${out}\n${err}")
endif()
message("a listed source missing: make fails, naming it")
file(RENAME ${gone}.away ${gone})
execute_process(COMMAND touch ${gone})
make_all("the source back" 1 "OPT=-O1" "CALIB=${cal}" "DFP=/opt/test-dfp/xc8")
make_all("nothing changed after that" 0 "OPT=-O1" "CALIB=${cal}" "DFP=/opt/test-dfp/xc8")

# The kept command is the recipe's compiler command, as make passes it to the shell (CALIB's quotes included).
file(READ ${build}/xc8-command.txt kept)
foreach(want "^${root}/fake-xc8-cc -mcpu=18F87J11 " " -O1 " " -DFW_CALIBRATION_HEADER='\"robot_cal.h\"' -I${root}/cal "
             " -Idead_reckoning " " dead_reckoning/dead_reckoning.c ")
  string(REGEX MATCH "${want}" found "${kept}")
  if(NOT found AND NOT want MATCHES "^ -DFW_")
    message(FATAL_ERROR "the kept command lacks '${want}':\n${kept}")
  endif()
endforeach()
string(FIND "${kept}" " -DFW_CALIBRATION_HEADER='\"robot_cal.h\"' -I${root}/cal " at)
if(at LESS 0)
  message(FATAL_ERROR "the kept command lacks CALIB's -D and folder:\n${kept}")
endif()
message("xc8 rebuilds: ${calls} compiles, each when an input or a setting changed, none otherwise")
