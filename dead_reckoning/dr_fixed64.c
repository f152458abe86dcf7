/* SPDX-License-Identifier: MIT */
/* dr_fixed64.c: rounding shifts of unsigned 64-bit values (dr_u64_t). No on-chip caller since dr_config_init rounds
 * on its own 16-bit digits; the host's exact reference for them (tests/common/dr_values.hpp). A file of its own so
 * that an image links it only when something calls it (gplib archives, docs/pic18.md). */
#include "dr_fixed.h"

/* *q = floor(v / 2^shift) as a 64-bit value (logical shift of the words; sign handled by callers), 0 <= shift <= 63.
 * Whole words and bytes first, then single bits: on an 8-bit MCU a shift by a variable count is a loop of one-bit
 * steps, and a shift by 8 a few byte moves (the general path's shifts by 17 and 30: 3 and 6 steps, not 17 and 30). */
static void dr_u64_shr(const dr_u64_t DR_RAM *v, uint8_t shift, dr_u64_t DR_RAM *q)
{
    uint32_t hi = v->hi;
    uint32_t lo = v->lo;
    if (shift >= 32u) {
        lo = hi;
        hi = 0u;
        shift = (uint8_t)(shift - 32u);
    }
    while (shift >= 8u) {
        lo = (lo >> 8) | (hi << 24);
        hi >>= 8;
        shift = (uint8_t)(shift - 8u);
    }
    while (shift != 0u) {
        lo = (lo >> 1) | (hi << 31);
        hi >>= 1;
        --shift;
    }
    q->hi = hi;
    q->lo = lo;
}

/* Rounding increment for v / 2^shift with ties to even, given the truncated quotient's low bit. The discarded bits
 * v mod 2^shift are above half = 2^(shift - 1) when the bit below the cut is set and any bit under it is too, half
 * when only that bit is, and below half when it is clear. */
static uint8_t dr_round_up(const dr_u64_t DR_RAM *v, uint8_t shift, uint32_t q_lo)
{
    dr_u64_t t;
    if (shift == 0u) {
        return 0u;
    }
    dr_u64_shr(v, (uint8_t)(shift - 1u), &t);
    if ((t.lo & 1u) == 0u) {
        return 0u; /* below half */
    }
    if (shift > 1u) {
        /* the bits under the half: v & (2^(shift - 1) - 1), the mask being all ones moved down by 65 - shift */
        dr_u64_t ones;
        ones.hi = 0xFFFFFFFFu;
        ones.lo = 0xFFFFFFFFu;
        dr_u64_shr(&ones, (uint8_t)(65u - shift), &t);
        if (((v->hi & t.hi) | (v->lo & t.lo)) != 0u) {
            return 1u; /* above half */
        }
    }
    return (uint8_t)(q_lo & 1u); /* a tie: round to even */
}

uint32_t dr_u64_shr_round(const dr_u64_t DR_RAM *v, uint8_t shift, uint8_t DR_RAM *overflow)
{
    dr_u64_t q;
    uint8_t up;
    uint32_t r;
    dr_u64_shr(v, shift, &q);
    up = dr_round_up(v, shift, q.lo);
    r = q.lo + up;
    if (q.hi != 0u || (up != 0u && r == 0u)) {
        *overflow = 1u;
        return 0u;
    }
    return r;
}
