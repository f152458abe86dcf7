# SPDX-License-Identifier: MIT
# Every source of the PIC18 image, relative to the project, one per line: Makefile.xc8 includes this file, and
# firmware/CMakeLists.txt reads it for the SDCC build of the test suite (tests/pic18). Only the on-chip folders
# (dead_reckoning/, hal/pic18/, firmware/) hold these; host-only code lives elsewhere (the host HAL in hal/host, the
# PS/2 sniffer in tools/sim/ps2) and never reaches the chip (the CTest xc8_makefile_dry_run checks both).
PIC18_SOURCES += dead_reckoning/dead_reckoning.c
PIC18_SOURCES += dead_reckoning/dr_config.c
PIC18_SOURCES += dead_reckoning/dr_eq6.c
PIC18_SOURCES += dead_reckoning/dr_pos.c
PIC18_SOURCES += dead_reckoning/dr_fixed.c
PIC18_SOURCES += dead_reckoning/dr_fixed64.c
PIC18_SOURCES += dead_reckoning/dr_fixed64_ops.c
PIC18_SOURCES += dead_reckoning/dr_fixed_mul32.c
PIC18_SOURCES += dead_reckoning/dr_tables.c
PIC18_SOURCES += dead_reckoning/dr_calib.c
PIC18_SOURCES += dead_reckoning/dr_slip_config.c
PIC18_SOURCES += hal/pic18/hal_pic18_board.c
PIC18_SOURCES += hal/pic18/hal_pic18_io.c
PIC18_SOURCES += hal/pic18/hal_pic18_isr.c
PIC18_SOURCES += hal/pic18/hal_pic18_pwm.c
PIC18_SOURCES += hal/pic18/hal_pic18_spi.c
PIC18_SOURCES += hal/pic18/hal_pic18_time.c
PIC18_SOURCES += hal/pic18/hal_pic18_uart.c
PIC18_SOURCES += hal/pic18/hal_ps2_pic18.c
PIC18_SOURCES += firmware/app/fw_app.c
PIC18_SOURCES += firmware/app/fw_app_cmd.c
PIC18_SOURCES += firmware/app/fw_app_store.c
PIC18_SOURCES += firmware/app/fw_calstore.c
PIC18_SOURCES += firmware/app/fw_flags.c
PIC18_SOURCES += firmware/app/main_pic18.c
PIC18_SOURCES += firmware/lcd/fw_lcd.c
PIC18_SOURCES += firmware/lcd/fw_lcd_pose.c
PIC18_SOURCES += firmware/log/fw_log.c
PIC18_SOURCES += firmware/log/fw_decimal.c
PIC18_SOURCES += firmware/log/fw_cmd.c
PIC18_SOURCES += firmware/motor/fw_controls.c
PIC18_SOURCES += firmware/motor/fw_path.c
PIC18_SOURCES += firmware/motor/fw_path_table2.c
PIC18_SOURCES += firmware/ps2/ps2_driver.c
PIC18_SOURCES += firmware/ps2/ps2_frame.c
PIC18_SOURCES += firmware/ps2/ps2_mouse.c
PIC18_SOURCES += firmware/ps2/ps2_packet.c
