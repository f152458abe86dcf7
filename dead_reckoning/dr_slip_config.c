/* SPDX-License-Identifier: MIT */
/* dr_slip_config.c: the slip detector's configuration check and its lateral gain from the mice's offset (setup time:
 * the tools and the calibration file's reader; docs/calibration.md). A file of its own so that an on-chip image links
 * it only when something calls it. */
#include "dr_calib.h"

#include "dr_fixed_inline.h"

dr_slip_config_status_t dr_slip_config_check(const dr_slip_config_t DR_RAM *cfg)
{
    if (cfg->window_log2 > DR_SLIP_WINDOW_LOG2_MAX) {
        return DR_SLIP_CONFIG_E_WINDOW;
    }
    if (cfg->residual_rel_shift > 15u || cfg->still_ratio_shift > 15u) {
        return DR_SLIP_CONFIG_E_SHIFT;
    }
    return DR_SLIP_CONFIG_OK;
}

int32_t dr_slip_lateral_gain_q16(uint16_t baseline_counts, int32_t offset_y_counts)
{
    uint32_t a = dr_u32_abs_inl(offset_y_counts);
    uint32_t num = (uint32_t)baseline_counts << 16;
    uint32_t q;
    uint32_t r;
    if (a == 0u || a < (((uint32_t)baseline_counts + 3u) >> 2)) { /* 4 |o_y| < D: |o_y| < ceil(D / 4) */
        return 0;
    }
    q = num / a;
    r = num % a;
    if (r >= a - r) {
        ++q;
    }
    if (q > 0x7FFFFFFFu) {
        return 0;
    }
    return (offset_y_counts < 0) ? -(int32_t)q : (int32_t)q;
}
