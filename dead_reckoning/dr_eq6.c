/* SPDX-License-Identifier: MIT */
/* dr_eq6.c: Eq. 6's rotation and the chord gain as public functions of their own (the tests and tools call them;
 * dr_step uses the steps inside, dead_reckoning.c). A file of its own so that an on-chip image links it only when
 * something calls it. */
#include "dead_reckoning.h"

#include "dr_core_internal.h"
#include "dr_fixed.h"
#include "dr_fixed_inline.h"

void dr_eq6_dtheta_bam48(const dr_config_t DR_RAM *cfg, int32_t dx_counts, int32_t dy_counts,
                         dr_u64_t DR_RAM *dtheta_bam48, uint8_t DR_RAM *saturated)
{
    uint16_t lo16 = 0u;
    uint32_t hi32 = 0u;
    /* Eq. 6's sign comes from y_r - y_l; with y_r = y_l it is undefined and the rotation is 0. */
    if (dy_counts != 0) {
        hi32 =
            dr_eq6_mag(cfg, (uint16_t)dr_u32_abs_inl(dy_counts), (uint16_t)dr_u32_abs_inl(dx_counts), &lo16, saturated);
    }
    dtheta_bam48->hi = hi32 >> 16;
    dtheta_bam48->lo = (hi32 << 16) | lo16;
    if (dy_counts < 0) {
        dr_u64_neg(dtheta_bam48, dtheta_bam48);
    }
}

int32_t dr_eq6_dtheta_bam32(const dr_config_t DR_RAM *cfg, int32_t dx_counts, int32_t dy_counts,
                            uint8_t DR_RAM *saturated)
{
    uint16_t lo16 = 0u;
    uint32_t hi32 = 0u;
    uint32_t dabs;
    if (dy_counts != 0) {
        hi32 =
            dr_eq6_mag(cfg, (uint16_t)dr_u32_abs_inl(dy_counts), (uint16_t)dr_u32_abs_inl(dx_counts), &lo16, saturated);
    }
    /* rounding ties to even is symmetric under negation: the magnitude's */
    dabs = dr_round_frac16(hi32, lo16);
    return (dy_counts < 0) ? (int32_t)(0u - dabs) : (int32_t)dabs;
}

uint32_t dr_chord_gain_q30(int32_t dtheta_bam32)
{
    uint32_t p = dr_u32_abs_inl(dtheta_bam32);
    return dr_chord_gain_abs_q30((p > 0x7FFFFFFFu) ? 0x7FFFFFFFu : p);
}
