/* SPDX-License-Identifier: MIT */
/* fw_app.c: the main-loop pass (fw_app.h). */
#include "fw_app.h"
#include "fw_app_cmd.h"

#include <stddef.h>

#include "fw_board_config.h"
#include "fw_lcd_pose.h"
#include "fw_version.h"
#include "hal_buttons.h"
#include "hal_leds.h"
#include "hal_time.h"
#include "hal_uart.h"

#ifdef FW_CALIBRATION_HEADER
/* A header written by `drtool calibrate --emit-header` (docs/calibration.md): DR_CALIB_PARAMS_INIT (a
 * dr_cal_params_t initialiser), DR_CALIB_BASELINE_COUNTS (D in calibrated counts) and
 * DR_CALIB_SLIP_CONFIG_INIT. Built with -DFW_CALIBRATION_HEADER='"robot_cal.h"'. Without it the
 * calibration is the identity: raw counts, D = FW_BASELINE_COUNTS, the default slip detector. */
#include FW_CALIBRATION_HEADER
#define FW_APP_BASELINE_COUNTS DR_CALIB_BASELINE_COUNTS
#else
#define FW_APP_BASELINE_COUNTS FW_BASELINE_COUNTS
#endif

/* The baseline is checked here at compile time against the core's range, so dr_config_init() accepts it
 * (fw_app_init() still returns the core's status rather than assume it). */
#if FW_APP_BASELINE_COUNTS < DR_BASELINE_MIN_COUNTS || FW_APP_BASELINE_COUNTS > DR_BASELINE_MAX_COUNTS
#error "the baseline must be within [DR_BASELINE_MIN_COUNTS, DR_BASELINE_MAX_COUNTS] counts (dead_reckoning.h)"
#endif

/* LEDs (RD0..RD7): what a person at the board sees without the LCD. */
#define FW_LED_HEARTBEAT 0x01u /* toggles every sample */
#define FW_LED_LEFT_OK 0x02u
#define FW_LED_RIGHT_OK 0x04u
#define FW_LED_RUNNING 0x08u
#define FW_LED_SLIP 0x10u
#define FW_LED_LOST 0x20u
#define FW_LED_UNCALIBRATED 0x40u /* built without a calibration header (Makefile.xc8 CALIB=): raw counts */

/* (a - b) as a signed difference of wrapping microsecond times: >= 0 when a is at or after b. */
static int32_t fw_time_diff(uint32_t a_us, uint32_t b_us)
{
    return (int32_t)(a_us - b_us);
}

/* The compiled-in calibration, as a get reply names it: the header's, or the nominal one (every axis at
 * FW_MOUSE_CPI, no yaw), which dr_cal_init_identity() applies exactly. */
#ifdef FW_CALIBRATION_HEADER
static const dr_cal_params_t k_default_cal = DR_CALIB_PARAMS_INIT;
#else
static const dr_cal_params_t k_default_cal = {{{(uint32_t)FW_MOUSE_CPI * 256u, (uint32_t)FW_MOUSE_CPI * 256u, 0u},
                                               {(uint32_t)FW_MOUSE_CPI * 256u, (uint32_t)FW_MOUSE_CPI * 256u, 0u}},
                                              (uint16_t)FW_MOUSE_CPI,
                                              0u};
#endif

void fw_app_copy_cal_params(dr_cal_params_t DR_RAM *dst, const dr_cal_params_t *src)
{
    uint8_t i;
    for (i = 0u; i < 2u; ++i) {
        dst->mouse[i].cpi_x_q8 = src->mouse[i].cpi_x_q8;
        dst->mouse[i].cpi_y_q8 = src->mouse[i].cpi_y_q8;
        dst->mouse[i].yaw_bam32 = src->mouse[i].yaw_bam32;
    }
    dst->unit_cpi = src->unit_cpi;
    dst->pair_yaw_bam32 = src->pair_yaw_bam32;
}

dr_config_status_t fw_app_use_default_cal(fw_app_t DR_RAM *app)
{
#ifdef FW_CALIBRATION_HEADER
    {
        static const dr_slip_config_t slip = DR_CALIB_SLIP_CONFIG_INIT;
        if (dr_cal_init(&app->cal, &k_default_cal) != DR_CAL_OK) {
            dr_cal_init_identity(&app->cal); /* a bad header: raw counts (tests/calib checks the headers) */
        }
        app->slip_cfg = slip;
    }
#else
    dr_cal_init_identity(&app->cal);
    dr_slip_config_default(&app->slip_cfg);
#endif
    fw_app_copy_cal_params(&app->cal_params, &k_default_cal);
    app->baseline_counts = (uint16_t)FW_APP_BASELINE_COUNTS;
    app->cal_uploaded = 0u;
    app->cal_crc8 = fw_cmd_cal_crc8(&k_default_cal, app->baseline_counts);
    return dr_config_init(&app->dr_cfg, app->baseline_counts);
}

static void fw_app_init_pipeline(fw_app_t DR_RAM *app)
{
    dr_cal_state_reset(&app->cal_state);
    dr_slip_state_reset(&app->slip_state);
    dr_pose_reset(&app->pose);
}

static uint8_t fw_lcd_flags(const fw_app_t DR_RAM *app);

/* Re-formats the pose screen into the LCD's frame buffer (the renderer pushes it out over the next
 * passes). */
static void fw_app_refresh_lcd(fw_app_t DR_RAM *app)
{
    char row0[FW_LCD_COLS];
    char row1[FW_LCD_COLS];
    fw_lcd_format_pose(&app->pose, fw_lcd_flags(app), app->cal_params.unit_cpi, row0, row1);
    fw_lcd_set_row(&app->lcd, 0u, row0);
    fw_lcd_set_row(&app->lcd, 1u, row1);
    app->lcd_refresh_pending = 0u;
    app->lcd_refreshes = (uint16_t)(app->lcd_refreshes + 1u);
}

dr_config_status_t fw_app_init(fw_app_t DR_RAM *app, uint32_t now_us)
{
    ps2_mouse_config_t mcfg;
    dr_config_status_t config;
    ps2_mouse_config_default(&mcfg);
    ps2_driver_init(&app->ps2, &mcfg, now_us);
    fw_lcd_init(&app->lcd, now_us);
    fw_log_init(&app->log);
    fw_path_init(&app->path, &fw_path_table2);
    fw_controls_init(&app->controls, now_us);
    config = fw_app_use_default_cal(app);
    fw_app_store_load(app); /* the EEPROM's newest valid slot, if any, replaces it (before the first header) */
    fw_app_init_pipeline(app);
    fw_cmd_line_clear(&app->cmd_line);
    app->cmd_ready = 0u;
    app->reply_len = 0u;
    hal_uart_rx_enable();
    app->next_sample_us = now_us + FW_SAMPLE_PERIOD_US;
    app->seq = 0u;
    app->last_flags = 0u;
    app->header_pending = 1u;
    app->process_pending = 0u;
    app->lcd_refresh_pending = 0u;
    app->lcd_refreshes = 0u;
    app->pending_flags = 0u;
    app->pending_t_us = now_us;
    app->sampling = 0u;
    app->samples = 0u;
    app->late_samples = 0u;
    fw_app_refresh_lcd(app);
    return config;
}

void fw_app_reset_pose(fw_app_t DR_RAM *app)
{
    fw_app_init_pipeline(app);
    app->header_pending = 1u;
}

void fw_app_ps2_edge(fw_app_t DR_RAM *app, uint8_t port, uint8_t data_bit, uint16_t t_us16)
{
    ps2_driver_clock_isr(&app->ps2, port, data_bit, t_us16);
}

/* Flags of one port's part of a sample. */
static uint16_t fw_port_flags(const ps2_port_sample_t *s, uint16_t missing, uint16_t lost)
{
    if (s->status == PS2_PORT_NOT_PRESENT || s->status == PS2_PORT_INITIALISING) {
        return missing;
    }
    return (s->status == PS2_PORT_COUNTS_LOST) ? lost : 0u;
}

/* The counts of the interval that just ended; the next interval starts at once (both mice together). */
static void fw_app_take_sample(fw_app_t DR_RAM *app, uint32_t now_us, uint16_t extra_flags)
{
    ps2_driver_take_sample(&app->ps2, &app->pending);
    /* A fresh clock read: the poll's Clock inhibit is timed from it (PS2_INHIBIT_MIN_US), and the pass's work
     * since now_us (the PS/2 poll, the controls, the path) would shorten the real hold on the PIC18. */
    (void)ps2_driver_start_sample(&app->ps2, hal_time_us());
    app->pending_flags = extra_flags;
    app->pending_t_us = now_us;
    app->process_pending = 1u;
}

/* The sample's computation, a few passes later (FW_PROCESS_DELAY_US). */
static void fw_app_process_sample(fw_app_t DR_RAM *app)
{
    const ps2_sample_t *sp = &app->pending;
    const uint32_t now_us = app->pending_t_us;
    const uint16_t extra_flags = app->pending_flags;
    dr_mouse_counts_t raw_l, raw_r, cal_l, cal_r, use_l, use_r;
    dr_slip_flags_t slip;
    dr_step_status_t st;
    fw_log_sample_t line;
    uint16_t flags = extra_flags;
    uint8_t ovf = 0u;

    app->process_pending = 0u;
    flags |= fw_port_flags(&sp->port[0], FW_FLAG_LEFT_MISSING, FW_FLAG_LEFT_LOST);
    flags |= fw_port_flags(&sp->port[1], FW_FLAG_RIGHT_MISSING, FW_FLAG_RIGHT_LOST);
    raw_l.dx_counts = sp->port[0].dx_counts;
    raw_l.dy_counts = sp->port[0].dy_counts;
    raw_r.dx_counts = sp->port[1].dx_counts;
    raw_r.dy_counts = sp->port[1].dy_counts;

    /* Calibration, slip/lift detection (a delay line of the window: docs/calibration.md), the core. */
    if (dr_cal_apply(&app->cal, &app->cal_state, &raw_l, &raw_r, &cal_l, &cal_r) != DR_CAL_APPLY_OK) {
        flags |= FW_FLAG_SATURATED;
    }
    /* A mouse that is missing (unplugged, re-initialising) or lost counts in this interval has an
     * incomplete reading: track from the other one (docs/firmware.md "Degraded mode"). The replay does
     * the same from the flags column. */
    flags = fw_flags_substitute_incomplete(flags, &cal_l, &cal_r);
    slip = dr_slip_step(&app->slip_cfg, &app->slip_state, &cal_l, &cal_r, &use_l, &use_r);
    if ((slip & (DR_SLIP_RESIDUAL | DR_SLIP_LIFT_LEFT | DR_SLIP_LIFT_RIGHT)) != 0u) {
        flags |= FW_FLAG_SLIP;
    }
    if ((slip & (DR_SLIP_DEGRADED_LEFT_ONLY | DR_SLIP_DEGRADED_RIGHT_ONLY)) != 0u) {
        flags |= FW_FLAG_DEGRADED;
    }
    if ((slip & DR_SLIP_SYNTH_SATURATED) != 0u) {
        flags |= FW_FLAG_SATURATED;
    }
    if ((slip & DR_SLIP_PRIMING) != 0u) {
        flags |= FW_FLAG_PRIMING;
    }
    st = dr_step(&app->dr_cfg, &app->pose, &use_l, &use_r, NULL);
    if (st != DR_STEP_OK) {
        flags |= FW_FLAG_SATURATED;
    }

    /* One trace-format line with the raw counts and the on-board pose after them. */
    line.seq = app->seq;
    line.t_us = now_us;
    line.left_dx = raw_l.dx_counts;
    line.left_dy = raw_l.dy_counts;
    line.right_dx = raw_r.dx_counts;
    line.right_dy = raw_r.dy_counts;
    line.flags = flags;
    line.board_x_q8 = dr_pos_to_q8(&app->pose.x, &ovf);
    line.board_y_q8 = dr_pos_to_q8(&app->pose.y, &ovf);
    line.board_heading_bam32 = app->pose.heading_bam32;
    if (app->header_pending != 0u) {
        /* The next segment's header is still waiting for room in the ring (a reset under a heavy load): it goes
         * first, so this line is dropped and counted; seq shows the gap. */
        fw_log_drop_sample(&app->log);
    } else {
        (void)fw_log_sample(&app->log, &line); /* a full ring drops and counts the line; seq shows the gap */
    }

    app->seq = (uint16_t)(app->seq + 1u);
    app->last_flags = flags;
    ++app->samples;
}

/* The LCD's flags: the last sample's, and the path's run state. */
static uint8_t fw_lcd_flags(const fw_app_t DR_RAM *app)
{
    uint16_t flags = app->last_flags;
    uint8_t f = 0u;
    switch (app->path.state) {
        case FW_PATH_RUNNING:
            f = (uint8_t)FW_LCD_RUN_RUNNING;
            break;
        case FW_PATH_PAUSED:
            f = (uint8_t)FW_LCD_RUN_STOPPED;
            break;
        case FW_PATH_DONE:
            f = (uint8_t)FW_LCD_RUN_DONE;
            break;
        default:
            break;
    }
    if ((flags & FW_FLAG_LEFT_MISSING) != 0u) {
        f |= FW_LCD_FLAG_LEFT_MISSING;
    }
    if ((flags & FW_FLAG_RIGHT_MISSING) != 0u) {
        f |= FW_LCD_FLAG_RIGHT_MISSING;
    }
    if ((flags & (FW_FLAG_LEFT_LOST | FW_FLAG_RIGHT_LOST)) != 0u) {
        f |= FW_LCD_FLAG_LOST_COUNTS;
    }
    if ((flags & (FW_FLAG_SLIP | FW_FLAG_DEGRADED)) != 0u) {
        f |= FW_LCD_FLAG_SLIP;
    }
    if ((flags & FW_FLAG_SATURATED) != 0u) {
        f |= FW_LCD_FLAG_SATURATED;
    }
    return f;
}

static void fw_app_leds(const fw_app_t DR_RAM *app)
{
    uint8_t m = (uint8_t)((app->samples & 1u) != 0u ? FW_LED_HEARTBEAT : 0u);
    if ((app->last_flags & FW_FLAG_LEFT_MISSING) == 0u) {
        m |= FW_LED_LEFT_OK;
    }
    if ((app->last_flags & FW_FLAG_RIGHT_MISSING) == 0u) {
        m |= FW_LED_RIGHT_OK;
    }
    if (app->path.state == (uint8_t)FW_PATH_RUNNING) {
        m |= FW_LED_RUNNING;
    }
    if ((app->last_flags & (FW_FLAG_SLIP | FW_FLAG_DEGRADED)) != 0u) {
        m |= FW_LED_SLIP;
    }
    if ((app->last_flags & (FW_FLAG_LEFT_LOST | FW_FLAG_RIGHT_LOST)) != 0u) {
        m |= FW_LED_LOST;
    }
#ifndef FW_CALIBRATION_HEADER
    m |= FW_LED_UNCALIBRATED;
#endif
    hal_leds_write(m);
}

void fw_app_step(fw_app_t DR_RAM *app, uint32_t now_us)
{
    uint8_t events;
    uint8_t owed;

    ps2_driver_poll(&app->ps2, now_us);

    events = fw_controls_step(&app->controls, now_us, hal_buttons_read());
    if ((events & FW_CONTROL_START_STOP) != 0u) {
        if (app->path.state == (uint8_t)FW_PATH_RUNNING) {
            fw_path_stop(&app->path);
        } else {
            fw_path_start(&app->path, now_us);
        }
    }
    if ((events & FW_CONTROL_RESET) != 0u) {
        fw_path_rewind(&app->path);
        fw_app_reset_pose(app);
    }
    fw_path_step(&app->path, now_us);

    owed = 0u;
    if (fw_time_diff(now_us, app->next_sample_us) >= 0 && app->sampling != 0u && app->process_pending != 0u) {
        /* A very late pass: the previous sample is still owed. It is computed at the end of this pass and the
         * take waits for the next pass, so that no poll starts after a long computation in the same pass (the
         * PS/2 inhibit and the LCD waits are timed from the pass's one clock reading, now_us). */
        owed = 1u;
    } else if (fw_time_diff(now_us, app->next_sample_us) >= 0) {
        uint16_t late = 0u;
        /* A whole period late: the periods in between are gone (counted, flagged; the counts are not:
         * the mice keep counting until the next Read Data). */
        while (fw_time_diff(now_us, app->next_sample_us) >= (int32_t)FW_SAMPLE_PERIOD_US) {
            app->next_sample_us += FW_SAMPLE_PERIOD_US;
            ++app->late_samples;
            late = FW_FLAG_LATE;
        }
        app->next_sample_us += FW_SAMPLE_PERIOD_US;
        if (app->sampling == 0u) {
            (void)ps2_driver_start_sample(&app->ps2, hal_time_us()); /* the first interval starts here (a fresh
                                                                      * clock read: as in fw_app_take_sample) */
            app->sampling = 1u;
        } else {
            fw_app_take_sample(app, now_us, late);
        }
    }

    /* The I/O that times itself from now_us comes before the long computations of the pass. */
    (void)fw_lcd_step(&app->lcd, now_us);

    /* The metadata header goes out before the next sample line (at boot and after a reset): formatting it takes
     * thousands of cycles, so it comes after the take and the LCD step. */
    if (app->header_pending != 0u) {
        fw_log_meta_t meta;
        meta.firmware_version = FW_VERSION_STRING;
        meta.baseline_counts = app->baseline_counts;
        meta.cpi = app->cal_params.unit_cpi;
        meta.sample_hz = (uint16_t)FW_SAMPLE_HZ;
        meta.calibration = app->cal_uploaded != 0u ? "stored" : "default"; /* an uploaded one is always stored */
        meta.calibration_crc8 = app->cal_crc8;
        if (fw_log_header(&app->log, &meta) == FW_LOG_OK) {
            app->header_pending = 0u;
        }
    }

    if (app->process_pending != 0u &&
        (owed != 0u || fw_time_diff(now_us, app->pending_t_us) >= (int32_t)FW_PROCESS_DELAY_US)) {
        fw_app_process_sample(app);
        fw_app_leds(app);
        if ((app->samples % FW_LCD_REFRESH_SAMPLES) == 0u) {
            app->lcd_refresh_pending = 1u; /* the next pass */
        }
    } else if (app->lcd_refresh_pending != 0u) {
        fw_app_refresh_lcd(app);
    } else {
        fw_app_cmd_answer(app);         /* a command's parse and its work (dr_cal_init) in a pass of their own */
        fw_app_store_step(app, now_us); /* an EEPROM write in progress: one transaction (after the LCD's: no overlap) */
    }
    fw_app_cmd_receive(app);
}

uint8_t fw_app_busy(const fw_app_t DR_RAM *app)
{
    return (uint8_t)((app->header_pending != 0u || app->process_pending != 0u || app->lcd_refresh_pending != 0u ||
                      app->cmd_ready != 0u || app->reply_len != 0u || fw_app_store_busy() != 0u ||
                      fw_lcd_status(&app->lcd) != FW_LCD_IDLE || ps2_driver_idle(&app->ps2) == 0u)
                         ? 1u
                         : 0u);
}

uint32_t fw_app_next_deadline_us(const fw_app_t DR_RAM *app, uint32_t now_us)
{
    uint32_t best = now_us + 1000u; /* never sleep more than a millisecond (PS/2 retry timers) */
    if (fw_time_diff(app->next_sample_us, best) < 0) {
        best = app->next_sample_us;
    }
    if (app->path.state == (uint8_t)FW_PATH_RUNNING && fw_time_diff(app->path.next_tick_us, best) < 0) {
        best = app->path.next_tick_us;
    }
    if (fw_time_diff(best, now_us) <= 0) {
        best = now_us + 1u;
    }
    return best;
}
