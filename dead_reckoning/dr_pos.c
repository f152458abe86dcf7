/* SPDX-License-Identifier: MIT */
/* dr_pos.c: a position's conversions for the log and the display, and dr_mouse_counts_copy (the firmware's; not on the
 * per-sample path). A file of its own so that an on-chip image links it only when something calls it. */
#include "dead_reckoning.h"

#include <limits.h>

#include "dr_fixed_inline.h"

int32_t dr_pos_to_q8(const dr_pos_t *pos, uint8_t *overflow)
{
    uint32_t low = (uint32_t)pos->frac_q16 & 0xFFu;
    int32_t q;
    if (pos->counts >= (int32_t)0x800000L || pos->counts < -(int32_t)0x800000L) {
        *overflow = 1u;
        return 0;
    }
    q = (int32_t)((uint32_t)pos->counts << 8) + (int32_t)(pos->frac_q16 >> 8);
    if (low > 0x80u || (low == 0x80u && (((uint32_t)q & 1u) != 0u))) {
        if (q == INT32_MAX) {
            *overflow = 1u;
            return 0;
        }
        q += 1;
    }
    return q;
}

int32_t dr_pos_to_counts(const dr_pos_t *pos)
{
    if (pos->frac_q16 > 0x8000u || (pos->frac_q16 == 0x8000u && (((uint32_t)pos->counts & 1u) != 0u))) {
        return (pos->counts == INT32_MAX) ? INT32_MAX : pos->counts + 1;
    }
    return pos->counts;
}

void dr_mouse_counts_copy(dr_mouse_counts_t DR_RAM *dst, const dr_mouse_counts_t DR_RAM *src)
{
    dr_mouse_counts_copy_inl(dst, src);
}
