# SPDX-License-Identifier: MIT
# The portable core: C99, also compiled as C++ (see tests/core for the C++20 build and warning checks).
set(DR_CORE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/dead_reckoning.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_fixed.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_tables.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_calib.c
  CACHE INTERNAL "Sources of the dead-reckoning core")
# AVR builds only: the fast step in assembly (avr/dr_step_avr.S is dr_step; the C dr_step becomes dr_step_c and takes
# every step the assembly hands over). Add these sources and these definitions to an avr-gcc image (docs/avr.md).
set(DR_CORE_AVR_ASM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/avr/dr_step_avr.S
  CACHE INTERNAL "AVR assembly fast step of the core")
set(DR_CORE_AVR_ASM_DEFINES -DDR_STEP_ASM=1 CACHE INTERNAL "Definitions for an AVR image with the assembly step")
add_library(dead_reckoning STATIC ${DR_CORE_SOURCES})
target_include_directories(dead_reckoning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dead_reckoning PRIVATE ${DR_C_WARNINGS} -Werror)
# Host builds: link-time optimisation lets the compiler inline dr_fixed.c's helpers into dr_step (28 % fewer
# instructions per step; drtool replay throughput, docs/benchmarks.md section 2). The AVR and PIC images are
# built from DR_CORE_SOURCES by their own rules, so this does not change them.
include(CheckIPOSupported)
check_ipo_supported(RESULT _dr_ipo OUTPUT _dr_ipo_output LANGUAGES C)
if(_dr_ipo AND NOT CMAKE_CROSSCOMPILING)
  set_property(TARGET dead_reckoning PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
