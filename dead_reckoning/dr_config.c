/* SPDX-License-Identifier: MIT */
/* dr_config.c: dr_config_init, Eq. 6's constant 1 / (2 pi D) from the baseline (configuration time, with the core's
 * only division and its 64-bit rounding shifts, dr_fixed64.c). */
#include "dead_reckoning.h"

#include "dr_fixed.h"

/* round(2^62 / (2 pi)) = 733972625820500307, as 16-bit digits, most significant first. */
static const uint16_t dr_inv_two_pi_q62[4] = {0x0A2Fu, 0x9836u, 0xE4E4u, 0x4153u};

dr_config_status_t dr_config_init(dr_config_t DR_RAM *cfg, uint16_t baseline_counts)
{
    uint32_t rem = 0u;
    uint16_t q[4];
    uint8_t i;
    dr_u64_t quot;
    uint8_t r = 0u;
    uint8_t ovf; /* set before each use, in the loop */
    uint32_t mant;

    if (baseline_counts < DR_BASELINE_MIN_COUNTS) {
        return DR_CONFIG_E_BASELINE_RANGE;
    }
    /* Long division, 16 bits at a time: 2^62 / (2 pi D). rem < D < 2^16, so each step fits 32 bits.
     * This is the only division of the core. */
    for (i = 0u; i < 4u; ++i) {
        uint32_t cur = (rem << 16) | dr_inv_two_pi_q62[i];
        q[i] = (uint16_t)(cur / baseline_counts);
        rem = cur % baseline_counts;
    }
    quot.hi = ((uint32_t)q[0] << 16) | q[1];
    quot.lo = ((uint32_t)q[2] << 16) | q[3];
    if (2u * rem >= baseline_counts) { /* round to nearest */
        quot.lo += 1u;
        quot.hi += (quot.lo == 0u) ? 1u : 0u;
    }
    /* Normalise: quot = mant * 2^r with mant in [2^31, 2^32). quot >= 2^43 for D <= 65535. */
    for (;;) {
        ovf = 0u;
        mant = dr_u64_shr_round(&quot, r, &ovf);
        if (ovf == 0u && mant >= 0x80000000u) {
            break;
        }
        ++r;
    }
    cfg->baseline_counts = baseline_counts;
    {
        /* 2^48 / (2 pi D) = quot / 2^14, < 2^42 for D >= 16. */
        dr_u64_t k48;
        dr_u64_shr_round64(&quot, 14u, &k48);
        cfg->rot48[0] = (uint16_t)(k48.lo & 0xFFFFu);
        cfg->rot48[1] = (uint16_t)(k48.lo >> 16);
        cfg->rot48[2] = (uint16_t)(k48.hi & 0xFFFFu);
    }
    cfg->rot_mant = mant;
    /* 2^32 / (2 pi D) = quot / 2^30 = mant * 2^(r - 30). */
    cfg->rot_shift = (uint8_t)(30u - r);
    return DR_CONFIG_OK;
}
