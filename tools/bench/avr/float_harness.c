/* SPDX-License-Identifier: MIT */
/* float_harness.c: the float Equations 1-18 (dr_float.c) on the AVR, on the link of tests/avr/avr_link.h:
 *   'C' u16 baseline_counts -> OK                          (resets the pose)
 *   'S' i16 left_dx, left_dy, right_dx, right_dy -> OK, f32 x, f32 y, f32 theta (IEEE bits, little-endian)
 *       with a MARK just before and just after the drf_step() call
 *   'E', 'I', 'Q': the link's common commands (tests/avr/avr_link_io.h) */
#include <stdint.h>
#include <string.h>

#include "avr_link_io.h"
#include "dr_float.h"

static drf_pose_t pose;
static drf_step_detail_t detail;
static float baseline;

static void out_f32(float v) {
    uint8_t b[4];
    uint8_t i;
    memcpy(b, &v, sizeof b);
    for (i = 0u; i < 4u; ++i) {
        out_u8(b[i]);
    }
}

int main(void) {
    for (;;) {
        uint8_t cmd = in_u8();
        switch (cmd) {
            case DR_AVR_CMD_CONFIG:
                baseline = (float)in_u16();
                pose.x = 0.0f;
                pose.y = 0.0f;
                pose.theta = 0.0f;
                out_u8(DR_AVR_REPLY_OK);
                break;
            case DR_AVR_CMD_STEP: {
                int16_t ldx = (int16_t)in_u16();
                int16_t ldy = (int16_t)in_u16();
                int16_t rdx = (int16_t)in_u16();
                int16_t rdy = (int16_t)in_u16();
                link_mark(0u);
                drf_step(&pose, ldx, ldy, rdx, rdy, baseline, &detail);
                link_mark(0u);
                out_u8(DR_AVR_REPLY_OK);
                out_f32(pose.x);
                out_f32(pose.y);
                out_f32(pose.theta);
                break;
            }
            default:
                if (!link_common_command(cmd)) out_u8(DR_AVR_REPLY_BAD_COMMAND);
                break;
        }
    }
}
