/* SPDX-License-Identifier: MIT */
/* dr_fixed_inline.h: inline forms of a few small helpers, for the core's own files only (dead_reckoning.c,
 * dr_calib.c, dr_fixed.c): each call they save costs tens of cycles on the PIC18 (the arguments go through SDCC's
 * software stack and the callee saves the registers it uses). Not in dr_fixed.h or dead_reckoning.h: SDCC emits a
 * static inline function into every file that includes its header, used or not. The public functions of the same
 * names without _inl are these, out of line (dr_fixed.c, dead_reckoning.c). Only small functions belong here: each
 * including file also gets an out-of-line copy of each. */
#ifndef DR_FIXED_INLINE_H
#define DR_FIXED_INLINE_H

#include <stdint.h>

#include "dead_reckoning.h"
#include "dr_fixed.h"

/* floor(x / 2^shift) for signed x (0 <= shift <= 31): the arithmetic shift (C99 leaves >> of a negative value to the
 * implementation; gcc, clang, avr-gcc, XC8 and SDCC shift arithmetically, and dr_fixed.c fails to compile on a
 * compiler that does not). */
static DR_INLINE int32_t dr_s32_asr_inl(int32_t x, uint8_t shift)
{
    return x >> shift;
}

/* |x| as uint32 (defined for INT32_MIN: the negation is unsigned). */
static DR_INLINE uint32_t dr_u32_abs_inl(int32_t x)
{
    return (x < 0) ? (uint32_t)(0u - (uint32_t)x) : (uint32_t)x;
}

/* *dst = *src, member by member (no struct assignment in on-chip code). */
static DR_INLINE void dr_mouse_counts_copy_inl(dr_mouse_counts_t DR_RAM *dst, const dr_mouse_counts_t DR_RAM *src)
{
    dst->dx_counts = src->dx_counts;
    dst->dy_counts = src->dy_counts;
}

#endif /* DR_FIXED_INLINE_H */
