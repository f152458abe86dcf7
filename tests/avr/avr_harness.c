/* SPDX-License-Identifier: MIT */
/* avr_harness.c: runs the fixed-point core on the AVR (avr-gcc -Os, 16-bit int) under the host's
 * commands (tests/avr/avr_link.h) and sends back the complete state after every step. */
#include <stdint.h>

#include "avr_link_io.h"
#include "dead_reckoning.h"

/* The link sends every field: the AVR has no padding, so a field added to the core's structs changes
 * their size and stops the build here until the link sends it too. */
typedef char dr_avr_pose_fields_all_sent[(sizeof(dr_pose_t) == DR_AVR_POSE_BYTES) ? 1 : -1];
typedef char dr_avr_report_fields_all_sent[(sizeof(dr_step_report_t) == DR_AVR_REPORT_BYTES) ? 1 : -1];
typedef char dr_avr_config_fields_all_sent[(sizeof(dr_config_t) == DR_AVR_CONFIG_REPLY_BYTES - 1u) ? 1 : -1];

static dr_config_t cfg;
static dr_pose_t pose;
static dr_mouse_counts_t left;
static dr_mouse_counts_t right;
static dr_step_report_t report;

#if defined(DR_AVR_ABI_PROBE)
uint16_t dr_avr_abi_call(const dr_config_t* c, dr_pose_t* p, const dr_mouse_counts_t* l, const dr_mouse_counts_t* r,
                         dr_step_report_t* rep);
#endif

static void out_pose(void) {
    out_u32((uint32_t)pose.x.counts);
    out_u16(pose.x.frac_q16);
    out_u32((uint32_t)pose.y.counts);
    out_u16(pose.y.frac_q16);
    out_u32(pose.heading_bam32);
    out_u16(pose.heading_frac_q16);
}

static void in_readings(void) {
    left.dx_counts = (int16_t)in_u16();
    left.dy_counts = (int16_t)in_u16();
    right.dx_counts = (int16_t)in_u16();
    right.dy_counts = (int16_t)in_u16();
}

static void cmd_step(void) {
    dr_step_status_t st;
    uint8_t ovf_x = 0u;
    uint8_t ovf_y = 0u;
    int32_t x_q8;
    int32_t y_q8;
    in_readings();
    link_mark(0u); /* MARK: the update starts */
    st = dr_step(&cfg, &pose, &left, &right, &report);
    link_mark(0u); /* MARK: the update is done */
    out_u8(DR_AVR_REPLY_OK);
    out_u8(st);
    out_pose();
    out_u32((uint32_t)report.dtheta_bam32);
    out_u32((uint32_t)report.residual_x_counts);
    out_u32((uint32_t)report.dx_world_q14);
    out_u32((uint32_t)report.dy_world_q14);
    out_u8(report.status);
    x_q8 = dr_pos_to_q8(&pose.x, &ovf_x);
    y_q8 = dr_pos_to_q8(&pose.y, &ovf_y);
    out_u32((uint32_t)x_q8);
    out_u32((uint32_t)y_q8);
    out_u8((uint8_t)(ovf_x | (uint8_t)(ovf_y << 1)));
    out_u32((uint32_t)dr_pos_to_counts(&pose.x));
    out_u32((uint32_t)dr_pos_to_counts(&pose.y));
}

int main(void) {
    for (;;) {
        uint8_t cmd = in_u8();
        switch (cmd) {
            case DR_AVR_CMD_CONFIG: {
                uint16_t d = in_u16();
                dr_config_status_t st;
                cfg.baseline_counts = 0u;
                cfg.rot_mant = 0u;
                cfg.rot_shift = 0u;
                cfg.rot48[0] = cfg.rot48[1] = cfg.rot48[2] = 0u;
                st = dr_config_init(&cfg, d);
                dr_pose_reset(&pose);
                out_u8(DR_AVR_REPLY_OK);
                out_u8((uint8_t)st);
                out_u16(cfg.baseline_counts);
                out_u32(cfg.rot_mant);
                out_u8(cfg.rot_shift);
                out_u16(cfg.rot48[0]);
                out_u16(cfg.rot48[1]);
                out_u16(cfg.rot48[2]);
                break;
            }
            case DR_AVR_CMD_SET_POSE:
                pose.x.counts = (int32_t)in_u32();
                pose.x.frac_q16 = in_u16();
                pose.y.counts = (int32_t)in_u32();
                pose.y.frac_q16 = in_u16();
                pose.heading_bam32 = in_u32();
                pose.heading_frac_q16 = in_u16();
                out_u8(DR_AVR_REPLY_OK);
                break;
            case DR_AVR_CMD_STEP: cmd_step(); break;
            case DR_AVR_CMD_STEP_NO_REPORT: {
                dr_step_status_t st;
                in_readings();
                link_mark(0u); /* MARK: the update starts (as the firmware calls it: no report) */
                st = dr_step(&cfg, &pose, &left, &right, (dr_step_report_t*)0);
                link_mark(0u); /* MARK: the update is done */
                out_u8(DR_AVR_REPLY_OK);
                out_u8(st);
                out_pose();
                break;
            }
            case DR_AVR_CMD_STEP_ABI: {
                uint8_t with_report;
                in_readings();
                with_report = in_u8();
#if defined(DR_AVR_ABI_PROBE)
                {
                    uint16_t r =
                        dr_avr_abi_call(&cfg, &pose, &left, &right, with_report ? &report : (dr_step_report_t*)0);
                    out_u8(DR_AVR_REPLY_OK);
                    out_u8((uint8_t)(r & 0xFFu));
                    out_u8((uint8_t)(r >> 8));
                }
#else
                (void)with_report;
                out_u8(DR_AVR_REPLY_OK);
                out_u8(0u);
                out_u8(0xFFu);
#endif
                out_pose();
                break;
            }
            default:
                if (!link_common_command(cmd)) out_u8(DR_AVR_REPLY_BAD_COMMAND);
                break;
        }
    }
}
