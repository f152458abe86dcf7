/* SPDX-License-Identifier: MIT */
/* avr_link.h: the byte link between an AVR harness running in simavr and the host program that drives it.
 *
 * Shared by the AVR side (avr-gcc, C99) and the host side (C++20, libsimavr). Three general-purpose I/O
 * registers of the ATmega1284P carry it (datasheet "General Purpose I/O Registers"); the host hooks their
 * data-space addresses with avr_register_io_read / avr_register_io_write:
 *   IN   (GPIOR1) every read returns the next byte the host queued (reading an empty queue is an error)
 *   OUT  (GPIOR2) every write sends one byte to the host
 *   MARK (GPIOR0) every write records simavr's cycle counter (avr->cycle) on the host
 * Multi-byte values are little-endian. A command is one byte followed by its arguments; every command
 * answers with DR_AVR_REPLY_OK (or DR_AVR_REPLY_BAD_COMMAND) followed by its fields, see each command.
 */
#ifndef DR_AVR_LINK_H
#define DR_AVR_LINK_H

#define DR_AVR_MCU_NAME "atmega1284p"
#define DR_AVR_ADDR_MARK 0x3Eu /* GPIOR0: I/O 0x1E + 0x20 */
#define DR_AVR_ADDR_IN 0x4Au   /* GPIOR1: I/O 0x2A + 0x20 */
#define DR_AVR_ADDR_OUT 0x4Bu  /* GPIOR2: I/O 0x2B + 0x20 */

#define DR_AVR_REPLY_OK 0xA5u
#define DR_AVR_REPLY_BAD_COMMAND 0x5Au

/* Commands of the fixed-point harness (tests/avr/avr_harness.c). */
enum {
    /* 'C' u16 baseline_counts -> OK, u8 dr_config_status, u16 baseline_counts, u32 rot_mant, u8 rot_shift.
     * Also resets the pose to (0, 0, 0). */
    DR_AVR_CMD_CONFIG = 'C',
    /* 'P' pose (see DR_AVR_POSE_BYTES) -> OK. Sets the pose (to start near the int32 limits). */
    DR_AVR_CMD_SET_POSE = 'P',
    /* 'S' i16 left_dx, left_dy, right_dx, right_dy -> OK, u8 returned status, pose, report,
     * i32 x_q8, i32 y_q8, u8 q8 overflow flags (bit 0: x, bit 1: y), i32 x_counts, i32 y_counts.
     * Writes MARK just before and just after the dr_step() call. */
    DR_AVR_CMD_STEP = 'S',
    /* 'N' the same four readings -> OK, u8 returned status, pose: dr_step() with report = NULL, as the firmware
     * calls it (firmware/app/fw_app.c). Writes MARK just before and just after the dr_step() call. */
    DR_AVR_CMD_STEP_NO_REPORT = 'N',
    /* 'E' -> OK: two MARK writes with nothing between them (the cost of the marks themselves). */
    DR_AVR_CMD_EMPTY_MARKS = 'E',
    /* 'I' -> OK, u8 sizeof(int), u8 sizeof(long), u8 sizeof(void *): proves the image is an 8-bit build. */
    DR_AVR_CMD_INFO = 'I',
    /* 'A' the four readings (as 'S'), u8 with_report -> OK, u8 returned status, u8 ABI faults (tests/avr/avr_abi_probe.S;
     * 0xFF: the image has no probe), pose: dr_step() called with a known value in every callee-saved register. */
    DR_AVR_CMD_STEP_ABI = 'A',
    /* 'Q' -> OK, then sleeps with interrupts off: simavr stops (cpu_Done). */
    DR_AVR_CMD_QUIT = 'Q'
};

/* Pose on the link: i32 x.counts, u16 x.frac_q16, i32 y.counts, u16 y.frac_q16, u32 heading_bam32,
 * u16 heading_frac_q16. */
#define DR_AVR_POSE_BYTES 18u
/* Report on the link: i32 dtheta_bam32, i32 residual_x_counts, i32 dx_world_q14, i32 dy_world_q14, u8 status. */
#define DR_AVR_REPORT_BYTES 17u
/* Reply to 'S' after the OK byte. */
#define DR_AVR_STEP_REPLY_BYTES (1u + DR_AVR_POSE_BYTES + DR_AVR_REPORT_BYTES + 4u + 4u + 1u + 4u + 4u)
/* Reply to 'N' after the OK byte. */
#define DR_AVR_STEP_NO_REPORT_REPLY_BYTES (1u + DR_AVR_POSE_BYTES)
/* Reply to 'C' after the OK byte. */
#define DR_AVR_CONFIG_REPLY_BYTES 14u

#endif /* DR_AVR_LINK_H */
