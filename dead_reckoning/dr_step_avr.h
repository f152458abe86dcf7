/* SPDX-License-Identifier: MIT */
/* dr_step_avr.h: the struct layout that avr/dr_step_avr.S (the AVR assembly fast step) relies on, as byte offsets.
 * Included by the assembly and by dead_reckoning.c, which checks every offset against the C structs with
 * offsetof when DR_STEP_ASM is set, so a change of dead_reckoning.h stops the AVR build instead of the step
 * reading the wrong bytes. Plain #defines only: the assembler's preprocessor reads this file too. */
#ifndef DR_STEP_AVR_H
#define DR_STEP_AVR_H

/* dr_config_t */
#define DR_AVR_CFG_ROT_MANT 2   /* uint32_t rot_mant */
#define DR_AVR_CFG_ROT_SHIFT 6  /* uint8_t rot_shift */
#define DR_AVR_CFG_ROT48 7      /* uint16_t rot48[3] */

/* dr_pose_t */
#define DR_AVR_POSE_X_COUNTS 0  /* int32_t x.counts */
#define DR_AVR_POSE_X_FRAC 4    /* uint16_t x.frac_q16 */
#define DR_AVR_POSE_Y_COUNTS 6  /* int32_t y.counts */
#define DR_AVR_POSE_Y_FRAC 10   /* uint16_t y.frac_q16 */
#define DR_AVR_POSE_HEADING 12  /* uint32_t heading_bam32 */
#define DR_AVR_POSE_HEADING_FRAC 16 /* uint16_t heading_frac_q16 */

/* dr_mouse_counts_t */
#define DR_AVR_MOUSE_DX 0       /* int16_t dx_counts */
#define DR_AVR_MOUSE_DY 2       /* int16_t dy_counts */

/* dr_step_report_t */
#define DR_AVR_REPORT_DTHETA 0  /* int32_t dtheta_bam32 */
#define DR_AVR_REPORT_RESIDUAL 4 /* int32_t residual_x_counts */
#define DR_AVR_REPORT_DX 8      /* int32_t dx_world_q14 */
#define DR_AVR_REPORT_DY 12     /* int32_t dy_world_q14 */
#define DR_AVR_REPORT_STATUS 16 /* dr_step_status_t status */

/* The C fast step's bounds that the assembly codes as immediates (dead_reckoning.c checks they agree). */
#define DR_AVR_FAST_READING_MAX 255   /* readings -255..256: DR_FAST_READING_MAX_COUNTS */
#define DR_AVR_FAST_SUM_MAX 255       /* |S_x| + |S_y| <= 255: DR_FAST_SUM_MAX_COUNTS */
#define DR_AVR_FAST_DTHETA_MAX 0x08000000 /* |dtheta| bound: DR_FAST_DTHETA_MAX_BAM32 (top byte 0x08) */
#define DR_AVR_HYP_A_MAX 63           /* DR_HYP_A_MAX */
#define DR_AVR_HYP_B_MAX 7            /* DR_HYP_B_MAX */
#define DR_AVR_SIN_LAST_INTERVAL 511  /* DR_SIN_TABLE_SIZE - 2 */
#define DR_AVR_OMK_C1 53901           /* DR_OMK_C1 */
#define DR_AVR_OMK_C2 26              /* DR_OMK_C2 */
#define DR_AVR_OMK_C4_FROM 2521       /* DR_OMK_C4_FROM */

#endif /* DR_STEP_AVR_H */
