/* SPDX-License-Identifier: MIT */
/* dr_core_internal.h: what dead_reckoning.c shares with the core's other files (dr_eq6.c), for the core only. The
 * steps of Eqs. 5-6 and the chord gain are external so that the public one-equation functions (dr_eq6.c) can live in
 * a file of their own, which an image links only when it calls them (gplib archives, docs/pic18.md). */
#ifndef DR_CORE_INTERNAL_H
#define DR_CORE_INTERNAL_H

#include <limits.h>
#include <stdint.h>

#include "dead_reckoning.h"
#include "dr_fixed.h"

/* The fast step's roundings to nearest, ties to even, are written without data-dependent branches where int is
 * wider than 16 bits (host CPUs, whose branch predictors miss such a branch about half the time: 64 -> 34 ns per
 * step), and as compare-and-branch on 8- and 16-bit MCUs (a branch costs a cycle or two there, the branch-free
 * form three more 32-bit additions: 1697 vs 1794 AVR cycles per step). Both give the same bits: the 8-bit test
 * compares the AVR build with the host build, and the core's tests also run on a host build with
 * DR_ROUND_BRANCHLESS=0. */
#ifndef DR_ROUND_BRANCHLESS
#if UINT_MAX > 0xFFFFu
#define DR_ROUND_BRANCHLESS 1
#else
#define DR_ROUND_BRANCHLESS 0
#endif
#endif

/* Eqs. 5-6: |dtheta| for a = |y_r - y_l| >= 1 and b = |x_r - x_l| (counts, <= 65535) in units of 2^-48 turn, as
 * (returned value) * 2^16 + *lo16. When it is half a turn or more (>= 2^47) sets *saturated = 1 and gives just under
 * half a turn, 2^47 - 2^16. (dead_reckoning.c) */
uint32_t dr_eq6_mag(const dr_config_t DR_RAM *cfg, uint16_t a, uint16_t b, uint16_t DR_RAM *lo16,
                    uint8_t DR_RAM *saturated);

/* dr_chord_gain_q30 for p = |dtheta_bam32| < 2^31. (dead_reckoning.c) */
uint32_t dr_chord_gain_abs_q30(uint32_t p);

/* q + f / 2^16 rounded to a whole number (modulo 2^32), ties to even: branch-free or compare-and-branch as
 * DR_ROUND_BRANCHLESS says (0x7FFF + (bit 0 of q) carries out of the fraction exactly for the values to round up). */
static DR_INLINE uint32_t dr_round_frac16(uint32_t q, uint16_t f)
{
#if DR_ROUND_BRANCHLESS
    return q + (((uint32_t)f + 0x7FFFu + (q & 1u)) >> 16);
#else
    if (f > 0x8000u || (f == 0x8000u && (q & 1u) != 0u)) {
        ++q;
    }
    return q;
#endif
}

#endif /* DR_CORE_INTERNAL_H */
