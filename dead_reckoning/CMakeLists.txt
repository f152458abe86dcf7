# SPDX-License-Identifier: MIT
# The portable core: C99, also compiled as C++ (see tests/core for the C++20 build and warning checks).
# Split so that an on-chip image links only what it calls (SDCC's images take the core from a gplib archive, and gplink
# takes an object from an archive only when something references it: docs/pic18.md). firmware/pic18_sources.mk lists
# the same files (tests/pic18 checks).
set(DR_CORE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/dead_reckoning.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_config.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_eq6.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_pos.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_fixed.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_fixed64.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_fixed64_ops.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_fixed_mul32.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_tables.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_calib.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dr_slip_config.c
  CACHE INTERNAL "Sources of the dead-reckoning core")
add_library(dead_reckoning STATIC ${DR_CORE_SOURCES})
target_include_directories(dead_reckoning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dead_reckoning PRIVATE ${DR_C_WARNINGS} -Werror)
# Host builds: link-time optimisation lets the compiler inline dr_fixed.c's helpers into dr_step (28 % fewer
# instructions per step; drtool replay throughput, docs/benchmarks.md section 2). The AVR and PIC images are
# built from DR_CORE_SOURCES by their own rules, so this does not change them.
include(CheckIPOSupported)
check_ipo_supported(RESULT _dr_ipo OUTPUT _dr_ipo_output LANGUAGES C)
# Not in the clang build of the fuzz targets (tests/fuzz): clang's LTO objects need a linker plugin Debian's clang does
# not install by default, and the fuzzers want every function instrumented as it is.
if(_dr_ipo AND NOT CMAKE_CROSSCOMPILING AND NOT DR_FUZZ_LIBFUZZER)
  set_property(TARGET dead_reckoning PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
