/* SPDX-License-Identifier: MIT */
/* fw_flags.c: the degraded-mode rule for incomplete readings (fw_flags.h). */
#include "fw_flags.h"

uint16_t fw_flags_substitute_incomplete(uint16_t flags, dr_mouse_counts_t DR_RAM *left, dr_mouse_counts_t DR_RAM *right)
{
    const uint16_t left_bad = (uint16_t)(flags & (FW_FLAG_LEFT_MISSING | FW_FLAG_LEFT_LOST));
    const uint16_t right_bad = (uint16_t)(flags & (FW_FLAG_RIGHT_MISSING | FW_FLAG_RIGHT_LOST));
    if (left_bad != 0u && right_bad == 0u) {
        dr_mouse_counts_copy(left, right);
        return (uint16_t)(flags | FW_FLAG_DEGRADED);
    }
    if (right_bad != 0u && left_bad == 0u) {
        dr_mouse_counts_copy(right, left);
        return (uint16_t)(flags | FW_FLAG_DEGRADED);
    }
    return flags;
}
