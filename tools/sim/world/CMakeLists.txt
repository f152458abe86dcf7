# SPDX-License-Identifier: MIT
# The firmware in the loop: firmware/app built with the host HAL, against the simulated robot, two
# bit-level PS/2 mouse emulators and the LCD model, in virtual time.
add_library(firmware_sim STATIC firmware_world.cpp uart_line.cpp eeprom_25lc256.cpp)
target_include_directories(firmware_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firmware_sim PUBLIC fw_app hal_host hal_ps2_host ps2_emulator drsim lcd_model)
target_compile_options(firmware_sim PRIVATE ${DR_CXX_WARNINGS})
