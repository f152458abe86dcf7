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

# Two images of the same harness: the portable C core (as XC8 builds it for the PIC18), and the core as the AVR
# build runs it, with the assembly fast step (dead_reckoning/avr/dr_step_avr.S). The second one counts the steps
# its assembly hands to the C code (the linker routes them through the harness's __wrap_dr_step_c), so the test
# can tell that the assembly really takes the common steps.
set(DR_AVR_HARNESS_ELF ${CMAKE_CURRENT_BINARY_DIR}/avr_harness.elf)
dr_add_avr_image(avr_harness
  OUTPUT ${DR_AVR_HARNESS_ELF}
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/avr_harness.c ${CMAKE_CURRENT_SOURCE_DIR}/avr_abi_probe.S ${DR_CORE_SOURCES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/dead_reckoning
  DEFINES -DDR_AVR_ABI_PROBE=1)
set(DR_AVR_HARNESS_ASM_ELF ${CMAKE_CURRENT_BINARY_DIR}/avr_harness_asm.elf)
dr_add_avr_image(avr_harness_asm
  OUTPUT ${DR_AVR_HARNESS_ASM_ELF}
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/avr_harness.c ${CMAKE_CURRENT_SOURCE_DIR}/avr_abi_probe.S ${DR_CORE_SOURCES}
          ${DR_CORE_AVR_ASM_SOURCES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/dead_reckoning
  DEFINES ${DR_CORE_AVR_ASM_DEFINES} -DDR_AVR_COUNT_HAND_OVERS=1 -DDR_AVR_ABI_PROBE=1
  LIBS -Wl,--wrap=dr_step_c)

foreach(_variant IN ITEMS c asm)
  if(_variant STREQUAL "c")
    set(_exe test_avr_bitexact)
    set(_elf ${DR_AVR_HARNESS_ELF})
    set(_image avr_harness)
    set(_prefix "avr.")
    set(_asm 0)
  else()
    set(_exe test_avr_bitexact_asm)
    set(_elf ${DR_AVR_HARNESS_ASM_ELF})
    set(_image avr_harness_asm)
    set(_prefix "avr.asm.")
    set(_asm 1)
  endif()
  add_executable(${_exe} test_avr_bitexact.cpp)
  add_dependencies(${_exe} ${_image})
  target_compile_definitions(${_exe} PRIVATE DR_AVR_HARNESS_ELF="${_elf}" DR_AVR_ASM_IMAGE=${_asm})
  target_link_libraries(${_exe} PRIVATE dr_avr_sim dead_reckoning GTest::gtest_main)
  target_compile_options(${_exe} PRIVATE ${DR_CXX_WARNINGS})
  gtest_discover_tests(${_exe} TEST_PREFIX "${_prefix}" PROPERTIES LABELS avr)
endforeach()
