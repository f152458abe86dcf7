/* SPDX-License-Identifier: MIT */
/* fw_app.h: the application: one main-loop pass, driven by the microsecond clock.
 *
 * Once per sample period (FW_SAMPLE_PERIOD_US, 100 Hz) it takes both mice's counts for the interval
 * that just ended (remote mode: one Read Data EB to both mice at the same instant, docs/ps2.md),
 * starts the next interval, calibrates the readings and runs the slip detector (dr_calib.h), moves
 * the pose with the core (dr_step) and queues one trace-format line for the serial port. Every pass
 * it also services the PS/2 driver, the buttons, the path table, the LCD renderer (one SPI
 * transaction at most) and the UART (two bytes at most). Nothing in a pass waits.
 *
 * PIC18: main_pic18.c calls fw_app_step(&app, hal_time_us()) forever; the PS/2 edge ISR calls
 * ps2_driver_edges_isr(&app.ps2, ...) (fw_app_ps2_edge() for one port). Host: the simulated world (tools/sim/world) does the same in virtual time.
 */
#ifndef FW_APP_H
#define FW_APP_H

#include <stdint.h>

#include "dead_reckoning.h"
#include "dr_calib.h"
#include "fw_controls.h"
#include "fw_lcd.h"
#include "fw_log.h"
#include "fw_path.h"
#include "ps2_driver.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sample rate: 100 Hz. At 12 in/s (the mice's top speed, hardware.md §3) and the nominal 203 cpi (FW_MOUSE_CPI) a mouse
 * moves about 24 counts per sample, far inside the 9-bit PS/2 range; a poll (EB + FA + 3 bytes, ~7 ms at the
 * slowest, 10 kHz, PS/2 clock: docs/ps2.md) fits the period. */
#ifndef FW_SAMPLE_HZ
#define FW_SAMPLE_HZ 100u
#endif
#define FW_SAMPLE_PERIOD_US (1000000UL / FW_SAMPLE_HZ)

/* Distance D between the mice, counts (4 in at the nominal 203.2 cpi, 812.8, by default; set it for your robot). */
#ifndef FW_BASELINE_COUNTS
#define FW_BASELINE_COUNTS 813u
#endif

/* The sample's computation (calibration, slip, core, log line, LCD) runs a few passes after the counts
 * were taken and the next poll started: by then the PS/2 inhibit (PS2_INHIBIT_MIN_US, timed from a clock
 * read a little after the take's) is over and the driver has handed the Read Data frames to the mice, so a
 * long computation does not delay the next interval's poll. */
#define FW_PROCESS_DELAY_US (PS2_INHIBIT_MIN_US + 100UL)

/* LCD refresh: the pose screen is re-formatted 5 times a second, in the pass after the one that computed a sample
 * (the formatting is the longest computation of the firmware after the sample's, docs/firmware.md "Measured": in
 * one pass with it, the two took more than a sample period on the PIC18). */
#define FW_LCD_REFRESH_SAMPLES (FW_SAMPLE_HZ / 5u)

#include "fw_flags.h"
#include "fw_cmd.h"
#include "fw_calstore.h"

/* A write to the EEPROM that has not finished its cycle after this long (4 x Twc) failed: WIP stuck at 1 (no chip
 * answering, SO floating high). */
#define FW_STORE_WRITE_TIMEOUT_US (4UL * FW_EE_WRITE_CYCLE_MAX_US)
/* The longest EEPROM transaction: instruction, 2 address bytes, a slot (the page write and the read-back). */
#define FW_STORE_XFER_BYTES (3u + FW_CALSTORE_SLOT_BYTES)

/* The calibration store's shell (fw_app_store.c, its one instance there): one set or clear at a time, written to
 * the older slot, one SPI transaction per main-loop pass. */
typedef struct {
    uint8_t state;       /* FW_STORE_* (fw_app_store.c) */
    uint8_t verb;        /* FW_CMD_SET or FW_CMD_CLEAR being stored (answered once verified) */
    uint8_t slot;        /* the slot being written */
    uint8_t newest;      /* the newest valid slot (the calibration in force), FW_CALSTORE_NONE for none */
    uint16_t newest_seq; /* its sequence number */
    uint16_t seq;        /* the sequence number being written */
    uint32_t since_us;   /* when the write cycle started (the page write's /CS rise) */
    uint16_t writes;     /* slots written and verified since boot (wraps) */
    uint16_t failures;   /* writes refused as FW_CMD_E_EEPROM since boot (saturates) */
    uint8_t image[FW_CALSTORE_SLOT_BYTES]; /* the slot being written */
    uint8_t xfer[FW_STORE_XFER_BYTES];     /* the transaction's bytes out, then in (hal_spi_transfer) */
} fw_store_t;

typedef struct {
    ps2_driver_t ps2;
    fw_lcd_t lcd;
    fw_log_t log;
    fw_path_exec_t path;
    fw_controls_t controls;
    dr_config_t dr_cfg;
    dr_pose_t pose;
    dr_cal_t cal;
    dr_cal_state_t cal_state;
    dr_slip_config_t slip_cfg;
    dr_slip_state_t slip_state;
    uint32_t next_sample_us;
    uint16_t seq;
    uint16_t last_flags;         /* flags of the last sample, for the LCD */
    uint8_t header_pending;      /* the metadata header still has to go out */
    uint8_t process_pending;     /* counts taken, computation not done yet */
    uint8_t lcd_refresh_pending; /* the pose screen is to be re-formatted in a pass of its own */
    uint16_t lcd_refreshes; /* pose screens formatted since boot (wraps): the host world charges each its CPU time */
    uint16_t pending_flags; /* flags known when the counts were taken (FW_FLAG_LATE) */
    uint32_t pending_t_us;  /* when they were taken */
    ps2_sample_t pending;   /* the counts */
    uint8_t sampling;       /* a poll has been started (the first take is after it) */
    uint32_t samples;       /* samples taken since boot */
    uint32_t late_samples;  /* samples taken a whole period late */
    /* The calibration in use (docs/serial-protocol.md): its parameters as a get reply names them (their unit_cpi
     * is the pose's counts per inch: the LCD's and the log's cpi), D in its counts, uploaded (1) or the compiled-in
     * default. */
    dr_cal_params_t cal_params;
    uint16_t baseline_counts;
    uint8_t cal_uploaded;
    uint8_t cal_crc8;       /* fw_cmd_cal_crc8 of it */
    fw_cmd_line_t cmd_line; /* the command line being received */
    uint8_t cmd_ready;      /* cmd_line holds a whole line, not answered yet */
    fw_cmd_t cmd;           /* the parsed command (scratch) */
    char reply[FW_CMD_REPLY_MAX];
    uint8_t reply_len; /* a reply waiting for room in the log's ring (0: none) */
} fw_app_t;

/* Power-up at now_us: everything initialised, the calibration the EEPROM's newest valid slot holds (else the
 * compiled-in one: three reads of the EEPROM, about 0.4 ms), the path idle (start with the RB0 button), the
 * metadata header queued. hal_board_init() must have run. Returns the core's dr_config_init() status for the
 * baseline: DR_CONFIG_OK for every baseline that compiles (fw_app.c checks the range with #error); on any other
 * the pose cannot be computed and the caller must not run fw_app_step(). */
dr_config_status_t fw_app_init(fw_app_t DR_RAM *app, uint32_t now_us);

/* One main-loop pass at now_us (hal_time_us()). Bounded work, never waits. Serial commands (fw_cmd.h) are read in
 * every pass and answered in a pass without a sample's computation or an LCD refresh (fw_app_cmd.c). */
void fw_app_step(fw_app_t DR_RAM *app, uint32_t now_us);

/* PS/2 Clock falling edge on port (0 left, 1 right) at t_us16 (the low 16 bits of the us clock), with the port's
 * Data level as the vector read it (interrupt context). */
void fw_app_ps2_edge(fw_app_t DR_RAM *app, uint8_t port, uint8_t data_bit, uint16_t t_us16);

/* Back to the start pose (reset button): pose, calibration remainders and slip window cleared, a new
 * metadata header queued (the log's next segment). */
void fw_app_reset_pose(fw_app_t DR_RAM *app);

/* Nonzero while a pass has work to do right away (LCD bytes to push, log bytes to send, a PS/2 poll
 * or command in flight, the header pending). The host world advances virtual time in small steps
 * then, and jumps to the next deadline otherwise. */
uint8_t fw_app_busy(const fw_app_t DR_RAM *app);

/* The earliest time after now_us at which an idle app has something to do (next sample, next path
 * tick; at most 1 ms ahead). */
uint32_t fw_app_next_deadline_us(const fw_app_t DR_RAM *app, uint32_t now_us);

#ifdef __cplusplus
}
#endif

#endif /* FW_APP_H */
