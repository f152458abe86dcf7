# SPDX-License-Identifier: MIT
# The 8-bit AVR toolchain and libsimavr, found once; used by tests/avr (bit-exact check) and
# tools/bench (cycle benchmark). Defines
#   DR_AVR_AVAILABLE   TRUE when avr-gcc, avr-libc and libsimavr are all there
#   DR_AVR_MISSING     what is missing, with the Debian package names (for the failing test's message)
#   DR_AVR_MCU         the simulated MCU (must match DR_AVR_MCU_NAME in avr_link.h)
#   dr_avr_sim         host library: one AVR image run in libsimavr (avr_sim.hpp)
#   dr_add_avr_image(<target> OUTPUT <elf> SOURCES <c and .S files> [INCLUDES <dirs>] [DEFINES <-D...>] [LIBS <-l...>])
#                      builds an AVR ELF image with avr-gcc -Os from CMake (one avr-gcc invocation).
# Included by both directories (the variables are per directory; the library target is made once).

set(DR_AVR_MCU atmega1284p)
set(DR_AVR_DIR ${CMAKE_CURRENT_LIST_DIR})
set(DR_AVR_MISSING "")

find_program(DR_AVR_GCC avr-gcc)
find_program(DR_AVR_SIZE avr-size)
find_program(DR_AVR_NM avr-nm)
find_path(DR_SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
find_library(DR_SIMAVR_LIBRARY simavr)
if(NOT DR_AVR_GCC OR NOT EXISTS "${DR_AVR_GCC}" OR NOT DR_AVR_SIZE OR NOT EXISTS "${DR_AVR_SIZE}")
  list(APPEND DR_AVR_MISSING "avr-gcc / avr-size (Debian packages gcc-avr, binutils-avr)")
else()
  # avr-libc: the MCU's register header must preprocess.
  set(_probe ${CMAKE_BINARY_DIR}/CMakeFiles/dr_avr_libc_probe.c)
  file(WRITE ${_probe} "#include <avr/io.h>\n#include <math.h>\nint main(void) { return GPIOR0; }\n")
  execute_process(COMMAND ${DR_AVR_GCC} -mmcu=${DR_AVR_MCU} -E ${_probe} -o ${_probe}.i
                  RESULT_VARIABLE _avr_libc_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _avr_libc_rc EQUAL 0)
    list(APPEND DR_AVR_MISSING "avr-libc headers for ${DR_AVR_MCU} (Debian package avr-libc)")
  endif()
endif()
if(NOT DR_SIMAVR_INCLUDE_DIR OR NOT EXISTS "${DR_SIMAVR_INCLUDE_DIR}/sim_avr.h" OR NOT DR_SIMAVR_LIBRARY
   OR NOT EXISTS "${DR_SIMAVR_LIBRARY}")
  list(APPEND DR_AVR_MISSING "libsimavr headers and library (Debian package libsimavr-dev)")
endif()
if(DR_AVR_MISSING STREQUAL "")
  set(DR_AVR_AVAILABLE TRUE)
else()
  set(DR_AVR_AVAILABLE FALSE)
  list(JOIN DR_AVR_MISSING "; " _missing_text)
  get_property(_told GLOBAL PROPERTY DR_AVR_MISSING_TOLD)
  if(NOT _told)
    set_property(GLOBAL PROPERTY DR_AVR_MISSING_TOLD TRUE)
    message(STATUS "AVR check: missing ${_missing_text}; the 'avr' tests will fail until tools/ensure-deps.sh installs them")
  endif()
endif()

if(DR_AVR_AVAILABLE AND NOT TARGET dr_avr_sim)
  add_library(dr_avr_sim STATIC ${DR_AVR_DIR}/avr_sim.cpp)
  target_include_directories(dr_avr_sim PUBLIC ${DR_AVR_DIR})
  # simavr's headers are not warning-clean: include them as system headers.
  target_include_directories(dr_avr_sim SYSTEM PRIVATE ${DR_SIMAVR_INCLUDE_DIR})
  target_link_libraries(dr_avr_sim PRIVATE ${DR_SIMAVR_LIBRARY})
  target_compile_options(dr_avr_sim PRIVATE ${DR_CXX_WARNINGS})
endif()

# The flags of every AVR image: -Os, 16-bit int, the project's C99 warnings as errors.
set(DR_AVR_CFLAGS -mmcu=${DR_AVR_MCU} -Os -std=c99 -pedantic ${DR_C_WARNINGS} -Werror
    -ffunction-sections -fdata-sections)

function(dr_add_avr_image target)
  cmake_parse_arguments(PARSE_ARGV 1 A "" "OUTPUT" "SOURCES;INCLUDES;DEFINES;DEPENDS;LIBS")
  set(_inc "")
  foreach(d IN LISTS A_INCLUDES)
    list(APPEND _inc -I${d})
  endforeach()
  set(_headers "")
  foreach(d IN LISTS A_INCLUDES)
    file(GLOB _h ${d}/*.h)
    list(APPEND _headers ${_h})
  endforeach()
  add_custom_command(
    OUTPUT ${A_OUTPUT}
    COMMAND ${DR_AVR_GCC} ${DR_AVR_CFLAGS} ${A_DEFINES} ${_inc} ${A_SOURCES} -Wl,--gc-sections ${A_LIBS} -o ${A_OUTPUT}
    COMMAND ${DR_AVR_SIZE} ${A_OUTPUT}
    DEPENDS ${A_SOURCES} ${_headers} ${A_DEPENDS}
    COMMENT "avr-gcc -Os -mmcu=${DR_AVR_MCU}: ${target}"
    COMMAND_EXPAND_LISTS VERBATIM)
  add_custom_target(${target} DEPENDS ${A_OUTPUT})
endfunction()
