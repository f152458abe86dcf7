# SPDX-License-Identifier: MIT
# Firmware: portable drivers and the application (C99), built here for the host; the PIC18 build is
# Makefile.xc8 (and, with SDCC, tests/pic18). Each subdirectory with a CMakeLists.txt is added.

# Every source of the PIC18 image, relative to the project: Makefile.xc8 lists the same ones (checked by the CTest
# xc8_makefile_dry_run), and tests/pic18 builds them with SDCC. Host-only files (the sniffer, the host receivers,
# the host HAL) are in neither.
set(DR_PIC18_FIRMWARE_SOURCES_REL
  dead_reckoning/dead_reckoning.c
  dead_reckoning/dr_fixed.c
  dead_reckoning/dr_tables.c
  dead_reckoning/dr_calib.c
  hal/pic18/hal_pic18_board.c
  hal/pic18/hal_pic18_io.c
  hal/pic18/hal_pic18_isr.c
  hal/pic18/hal_pic18_pwm.c
  hal/pic18/hal_pic18_spi.c
  hal/pic18/hal_pic18_time.c
  hal/pic18/hal_pic18_uart.c
  hal/ps2_pic18/hal_ps2_pic18.c
  firmware/app/fw_app.c
  firmware/app/fw_flags.c
  firmware/app/main_pic18.c
  firmware/lcd/fw_lcd.c
  firmware/lcd/fw_lcd_pose.c
  firmware/log/fw_log.c
  firmware/motor/fw_controls.c
  firmware/motor/fw_path.c
  firmware/motor/fw_path_table2.c
  firmware/ps2/ps2_driver.c
  firmware/ps2/ps2_frame.c
  firmware/ps2/ps2_mouse.c
  firmware/ps2/ps2_packet.c
  CACHE INTERNAL "The on-chip sources of the PIC18 firmware, relative to the project")
file(GLOB _fw_subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS _fw_subdirs)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
