/* SPDX-License-Identifier: MIT */
/* dr_fixed_mul32.c: the rounded signed 32 x 32 product (dr_mul_s32_s32_shr_round). No on-chip caller since
 * dr_cal_init takes dr_mul_u31_u31_shr30_round; kept as the host's exact reference (dr_calib.c's Q30 products
 * round as it does, tests/core). A file of its own so that an image links it only when something calls it. */
#include "dr_fixed.h"

#include "dr_fixed_inline.h"

int32_t dr_mul_s32_s32_shr_round(int32_t a, int32_t b, uint8_t shift, uint8_t DR_RAM *overflow)
{
    /* The magnitude's 64-bit product in two words and its rounding in this one function, with no dr_u64_t (written when the
     * calibration and the slip detector ran it per sample, where the nested helpers' frames made the PIC18's deepest
     * software-stack use). Words, then bytes, then bits moved out, the bits below the half ORed into sticky. */
    uint32_t am = dr_u32_abs_inl(a);
    uint32_t bm = dr_u32_abs_inl(b);
    uint16_t ah = (uint16_t)(am >> 16);
    uint16_t al = (uint16_t)(am & 0xFFFFu);
    uint16_t bh = (uint16_t)(bm >> 16);
    uint16_t bl = (uint16_t)(bm & 0xFFFFu);
    uint32_t lo = dr_mul_u16_u16(al, bl);
    uint32_t lh = dr_mul_u16_u16(al, bh);
    uint32_t mid = lh + dr_mul_u16_u16(ah, bl); /* may carry into bit 32 */
    uint32_t hi = dr_mul_u16_u16(ah, bh) + (mid >> 16) + ((mid < lh) ? 0x10000u : 0u);
    uint32_t t = lo + (mid << 16);
    uint32_t sticky = 0u;
    uint8_t s = (uint8_t)(shift - 1u); /* to the bit below the cut (the half) */
    hi += (t < lo) ? 1u : 0u;
    lo = t;
    if (s >= 32u) {
        sticky = lo;
        lo = hi;
        hi = 0u;
        s = (uint8_t)(s - 32u);
    }
    while (s >= 8u) {
        sticky |= lo & 0xFFu;
        lo = (lo >> 8) | (hi << 24);
        hi >>= 8;
        s = (uint8_t)(s - 8u);
    }
    while (s != 0u) {
        sticky |= lo & 1u;
        lo = (lo >> 1) | (hi << 31);
        hi >>= 1;
        --s;
    }
    /* (hi:lo) = |a b| / 2^(shift - 1): bit 0 the half, the quotient above it */
    t = (lo >> 1) | (hi << 31);
    if ((lo & 1u) != 0u && (sticky != 0u || (t & 1u) != 0u)) {
        ++t;
        /* cppcheck-suppress knownConditionTrueFalse ; t is unsigned: 0xFFFFFFFF + 1 wraps to 0, the carry is real */
        hi += (t == 0u) ? 2u : 0u; /* the carry out of the quotient's low word */
    }
    if ((hi >> 1) != 0u || t > 0x7FFFFFFFu) {
        *overflow = 1u;
        return 0;
    }
    return ((a < 0) != (b < 0)) ? -(int32_t)t : (int32_t)t;
}
