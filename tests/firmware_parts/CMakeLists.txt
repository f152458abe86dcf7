# SPDX-License-Identifier: MIT
# Unit tests of the firmware platform parts (label "firmware"): timing constants, LCD driver against
# the LCD model, pose screen, path executor and buttons, serial log formatter.
add_executable(test_firmware_parts
  test_timing.cpp
  test_lcd.cpp
  test_log.cpp
  test_motor.cpp
  test_hal_host.cpp
  test_flags.cpp
  test_cmd.cpp
  test_calstore.cpp)
target_link_libraries(test_firmware_parts PRIVATE fw_lcd fw_log fw_cmd fw_calstore fw_motor fw_flags hal_host lcd_model dead_reckoning drtool_common
  GTest::gtest_main)
target_compile_options(test_firmware_parts PRIVATE ${DR_CXX_WARNINGS})
target_compile_definitions(test_firmware_parts PRIVATE FW_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_firmware_parts PROPERTIES LABELS "firmware")

add_executable(test_firmware_lcd_mm test_lcd_mm.cpp)
target_link_libraries(test_firmware_lcd_mm PRIVATE fw_lcd_mm dead_reckoning GTest::gtest_main)
target_compile_options(test_firmware_lcd_mm PRIVATE ${DR_CXX_WARNINGS})
gtest_discover_tests(test_firmware_lcd_mm PROPERTIES LABELS "firmware")

# The same parts on an 8-bit AVR in simavr (needs gcc-avr, avr-libc, libsimavr-dev; see docs/avr.md):
# byte-identical output to the host build, and cycle figures. Skipped when the AVR tools are absent.
if(DR_BUILD_AVR)
  include(${PROJECT_SOURCE_DIR}/tests/avr/avr_toolchain.cmake)
  if(DR_AVR_AVAILABLE)
    set(_fw_avr_elf ${CMAKE_CURRENT_BINARY_DIR}/avr_fw_harness.elf)
    dr_add_avr_image(avr_fw_harness
      OUTPUT ${_fw_avr_elf}
      SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/avr_fw_harness.c ${DR_CORE_SOURCES}
              ${PROJECT_SOURCE_DIR}/firmware/lcd/fw_lcd.c ${PROJECT_SOURCE_DIR}/firmware/lcd/fw_lcd_pose.c
              ${PROJECT_SOURCE_DIR}/firmware/log/fw_log.c ${PROJECT_SOURCE_DIR}/firmware/log/fw_decimal.c
              ${PROJECT_SOURCE_DIR}/firmware/motor/fw_path.c
              ${PROJECT_SOURCE_DIR}/firmware/motor/fw_path_table2.c
      INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/avr ${PROJECT_SOURCE_DIR}/dead_reckoning
               ${PROJECT_SOURCE_DIR}/hal/include ${PROJECT_SOURCE_DIR}/hal/board
               ${PROJECT_SOURCE_DIR}/firmware/lcd ${PROJECT_SOURCE_DIR}/firmware/log ${PROJECT_SOURCE_DIR}/firmware/motor)
    add_executable(test_firmware_avr test_avr_fw.cpp)
    add_dependencies(test_firmware_avr avr_fw_harness)
    target_compile_definitions(test_firmware_avr PRIVATE FW_AVR_HARNESS_ELF="${_fw_avr_elf}")
    target_include_directories(test_firmware_avr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/avr)
    target_link_libraries(test_firmware_avr PRIVATE dr_avr_sim fw_lcd fw_log fw_motor hal_host dead_reckoning
                          GTest::gtest_main)
    target_compile_options(test_firmware_avr PRIVATE ${DR_CXX_WARNINGS})
    gtest_discover_tests(test_firmware_avr TEST_PREFIX "avr_fw.")
    dr_gtest_labels(test_firmware_avr firmware avr)
  endif()
endif()

# The firmware parts must also compile as C++ (codebase rule): the same sources as C++20 with the
# project's C++ warnings as errors (source properties are per directory: the C libraries are unaffected).
set(_fw_cxx_sources
  ${PROJECT_SOURCE_DIR}/firmware/lcd/fw_lcd.c ${PROJECT_SOURCE_DIR}/firmware/lcd/fw_lcd_pose.c
  ${PROJECT_SOURCE_DIR}/firmware/log/fw_log.c ${PROJECT_SOURCE_DIR}/firmware/log/fw_decimal.c
  ${PROJECT_SOURCE_DIR}/firmware/log/fw_cmd.c
              ${PROJECT_SOURCE_DIR}/firmware/motor/fw_path.c
  ${PROJECT_SOURCE_DIR}/firmware/motor/fw_path_table2.c ${PROJECT_SOURCE_DIR}/firmware/motor/fw_controls.c)
set_source_files_properties(${_fw_cxx_sources} PROPERTIES LANGUAGE CXX)
add_library(fw_parts_as_cxx OBJECT ${_fw_cxx_sources})
target_link_libraries(fw_parts_as_cxx PRIVATE fw_lcd fw_log fw_cmd fw_motor)
target_compile_options(fw_parts_as_cxx PRIVATE ${DR_CXX_WARNINGS} -Werror -x c++)
