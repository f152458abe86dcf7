# SPDX-License-Identifier: MIT
# The 8-bit check (CTest label `avr`): the core built with avr-gcc -Os for an ATmega1284P (8-bit MCU,
# 16-bit int) and run in libsimavr must match the host build bit for bit at every step (docs/avr.md).
# Without the AVR tools the host build still works, and the `avr` test FAILS saying what to install.
if(NOT DR_BUILD_AVR)
  return()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/avr_toolchain.cmake)

if(NOT DR_AVR_AVAILABLE)
  list(JOIN DR_AVR_MISSING "; " _missing)
  add_test(NAME avr.toolchain
           COMMAND ${CMAKE_COMMAND} "-DMISSING=${_missing}" -P ${CMAKE_CURRENT_SOURCE_DIR}/avr_missing.cmake)
  set_tests_properties(avr.toolchain PROPERTIES LABELS avr)
  return()
endif()

# The harness image: the portable C core (DR_CORE_SOURCES, the same files as every other build), with the ABI probe
# (avr_abi_probe.S: checks that dr_step keeps the registers the avr-gcc calling convention makes the callee save).
set(DR_AVR_HARNESS_ELF ${CMAKE_CURRENT_BINARY_DIR}/avr_harness.elf)
dr_add_avr_image(avr_harness
  OUTPUT ${DR_AVR_HARNESS_ELF}
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/avr_harness.c ${CMAKE_CURRENT_SOURCE_DIR}/avr_abi_probe.S ${DR_CORE_SOURCES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/dead_reckoning
  DEFINES -DDR_AVR_ABI_PROBE=1)

add_executable(test_avr_bitexact test_avr_bitexact.cpp)
add_dependencies(test_avr_bitexact avr_harness)
target_compile_definitions(test_avr_bitexact PRIVATE DR_AVR_HARNESS_ELF="${DR_AVR_HARNESS_ELF}")
target_link_libraries(test_avr_bitexact PRIVATE dr_avr_sim dead_reckoning GTest::gtest_main)
target_compile_options(test_avr_bitexact PRIVATE ${DR_CXX_WARNINGS})
gtest_discover_tests(test_avr_bitexact TEST_PREFIX "avr." PROPERTIES LABELS avr)
