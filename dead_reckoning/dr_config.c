/* SPDX-License-Identifier: MIT */
/* dr_config.c: dr_config_init, Eq. 6's constant 1 / (2 pi D) from the baseline (configuration time, with the core's
 * only division). */
#include "dead_reckoning.h"

#include "dr_fixed.h"

#define DR_CFG_DIGITS 4u

/* round(2^62 / (2 pi)) = 733972625820500307, as 16-bit digits, most significant first. */
static const uint16_t dr_inv_two_pi_q62[DR_CFG_DIGITS] = {0x0A2Fu, 0x9836u, 0xE4E4u, 0x4153u};

/* v += 1 modulo 2^64 (16-bit digits, most significant first). */
static void dr_cfg_increment(uint16_t DR_RAM *v)
{
    uint8_t i = DR_CFG_DIGITS;
    while (i != 0u) {
        --i;
        ++v[i];
        if (v[i] != 0u) {
            return;
        }
    }
}

/* *out = v / 2^shift rounded to nearest, ties to even (v unsigned, 16-bit digits, most significant first): the
 * rounding of dr_u64_shr_round (dr_fixed64.c), one bit per step, which is slow but small and
 * runs at configuration time only. Its own digits rather than that helper so that an on-chip image links no 64-bit
 * helper (docs/pic18.md). */
static void dr_cfg_shr_round(const uint16_t DR_RAM *v, uint8_t shift, uint16_t DR_RAM *out)
{
    uint8_t half = 0u;   /* the last bit shifted out */
    uint8_t sticky = 0u; /* any bit below it */
    uint8_t i;
    for (i = 0u; i < DR_CFG_DIGITS; ++i) {
        out[i] = v[i];
    }
    while (shift != 0u) {
        uint16_t carry = 0u;
        sticky |= half;
        half = (uint8_t)(out[DR_CFG_DIGITS - 1u] & 1u);
        for (i = 0u; i < DR_CFG_DIGITS; ++i) {
            uint16_t d = out[i];
            out[i] = (uint16_t)((d >> 1) | carry);
            carry = (uint16_t)(d << 15);
        }
        --shift;
    }
    if (half != 0u && (sticky != 0u || (out[DR_CFG_DIGITS - 1u] & 1u) != 0u)) {
        dr_cfg_increment(out);
    }
}

dr_config_status_t dr_config_init(dr_config_t DR_RAM *cfg, uint16_t baseline_counts)
{
    uint32_t rem = 0u;
    uint16_t quot[DR_CFG_DIGITS];
    uint16_t t[DR_CFG_DIGITS];
    uint8_t i;
    uint8_t r = 0u;

    if (baseline_counts < DR_BASELINE_MIN_COUNTS) {
        return DR_CONFIG_E_BASELINE_RANGE;
    }
    /* Long division, 16 bits at a time: 2^62 / (2 pi D). rem < D < 2^16, so each step fits 32 bits.
     * This is the only division of the core. */
    for (i = 0u; i < DR_CFG_DIGITS; ++i) {
        uint32_t cur = (rem << 16) | dr_inv_two_pi_q62[i];
        quot[i] = (uint16_t)(cur / baseline_counts);
        rem = cur % baseline_counts;
    }
    if (2u * rem >= baseline_counts) { /* round to nearest */
        dr_cfg_increment(quot);
    }
    /* Normalise: quot = mant * 2^r with mant in [2^31, 2^32), the first r at which the rounded quotient fits 32 bits.
     * quot >= 2^43 for D <= 65535. */
    for (;;) {
        dr_cfg_shr_round(quot, r, t);
        if (t[0] == 0u && t[1] == 0u && (t[2] & 0x8000u) != 0u) {
            break;
        }
        ++r;
    }
    cfg->rot_mant = ((uint32_t)t[2] << 16) | t[3];
    /* 2^32 / (2 pi D) = quot / 2^30 = mant * 2^(r - 30). */
    cfg->rot_shift = (uint8_t)(30u - r);
    cfg->baseline_counts = baseline_counts;
    /* 2^48 / (2 pi D) = quot / 2^14, < 2^42 for D >= 16. */
    dr_cfg_shr_round(quot, 14u, t);
    cfg->rot48[0] = t[3];
    cfg->rot48[1] = t[2];
    cfg->rot48[2] = t[1];
    return DR_CONFIG_OK;
}
