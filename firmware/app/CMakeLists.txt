# SPDX-License-Identifier: MIT
# The application (portable C99): one main-loop pass over the PS/2 driver, calibration + slip
# detection + core, path table, buttons, LCD and serial log. main_pic18.c is the PIC18 entry point
# (Makefile.xc8; compiled on the host by tests/pic18_regcheck).
# fw_flags: the log's flag bits and the degraded-mode rule, shared with the host replay.
add_library(fw_flags STATIC fw_flags.c)
target_include_directories(fw_flags PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fw_flags PUBLIC dead_reckoning)
target_compile_options(fw_flags PRIVATE ${DR_C_WARNINGS} -Werror)

# fw_version: the firmware's version (fw_version.h), also the CMake project's.
add_library(fw_version INTERFACE)
target_include_directories(fw_version INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# fw_calstore: the EEPROM calibration slots' format (pure: no HAL), for the shell fw_app_store.c and its tests.
add_library(fw_calstore STATIC fw_calstore.c)
target_include_directories(fw_calstore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fw_calstore PUBLIC fw_cmd dead_reckoning)
target_compile_options(fw_calstore PRIVATE ${DR_C_WARNINGS} -Werror)

add_library(fw_app STATIC fw_app.c fw_app_cmd.c fw_app_store.c)
target_include_directories(fw_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fw_app PUBLIC fw_flags dead_reckoning ps2 fw_lcd fw_log fw_cmd fw_calstore fw_motor hal_contract fw_board fw_version)
target_compile_options(fw_app PRIVATE ${DR_C_WARNINGS} -Werror)
