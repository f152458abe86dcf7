/* SPDX-License-Identifier: MIT */
/* dead_reckoning.c: the paper's Equations 1-18 in fixed point (continuous forms: docs/equations.md). */
#include "dead_reckoning.h"

#include <limits.h>
#include <stddef.h>

#include "dr_fixed.h"
#include "dr_core_internal.h"
#include "dr_fixed_inline.h"
#include "dr_tables.h"

#define DR_BAM32_QUARTER_TURN 0x40000000u
#define DR_Q30_ONE 0x40000000u

void dr_pose_reset(dr_pose_t DR_RAM *pose)
{
    pose->x.counts = 0;
    pose->x.frac_q16 = 0u;
    pose->y.counts = 0;
    pose->y.frac_q16 = 0u;
    pose->heading_bam32 = 0u;
    pose->heading_frac_q16 = 0u;
}

/* 16 x 16 -> 32 bit product, inline (avr-gcc: __umulhisi3 without the wrapper's call, where it does not
 * combine products into a wider multiply). */
static DR_INLINE uint32_t dr_mulu16(uint16_t a, uint16_t b)
{
#if defined(DR_MUL_U16_ASM)
    return dr_mul_u16_u16(a, b);
#else
    return (uint32_t)a * b;
#endif
}

/* a * b modulo 2^32 (two's complement), inline: for sums of products whose total fits although a term may not
 * (avr-gcc calls its 32 x 16 __mulshisi3 directly, not the 32 x 32 __mulsi3). */
static DR_INLINE uint32_t dr_mul_u32_s16_wrap(uint32_t a, int16_t b)
{
#if defined(DR_MUL_U16_ASM)
    /* From two 16 x 16 products: a * b = a * (b mod 2^16) - (b < 0 ? a * 2^16 : 0), modulo 2^32. */
    uint16_t bu = (uint16_t)b;
    uint32_t p = dr_mul_u16_u16((uint16_t)(a & 0xFFFFu), bu) + (dr_mul_u16_u16((uint16_t)(a >> 16), bu) << 16);
    return (b < 0) ? p - (a << 16) : p;
#else
    int32_t wide = b;
    uint32_t bits = (uint32_t)wide; /* b modulo 2^32 */
    return a * bits;
#endif
}

/* Eqs. 5-6's magnitude (dr_core_internal.h). */
uint32_t dr_eq6_mag(const dr_config_t DR_RAM *cfg, uint16_t a, uint16_t b, uint16_t DR_RAM *lo16,
                    uint8_t DR_RAM *saturated)
{
    uint32_t hi;
    if (b == 0u) {
        /* x_r = x_l: the law-of-cosines side is |y_r - y_l| exactly; times 2^48/(2 pi D) with three 16 x 16 products:
         * |dtheta| / 2^16 = p2 * 2^16 + p1 + p0 / 2^16 (p1 + p0 / 2^16 < 2^32). */
        uint32_t p0 = dr_mulu16(a, cfg->rot48[0]);
        uint32_t p2 = dr_mul_u16_u16(a, cfg->rot48[2]);
        uint32_t t = dr_mul_u16_u16(a, cfg->rot48[1]) + (uint16_t)(p0 >> 16);
        *lo16 = (uint16_t)(p0 & 0xFFFFu);
        if (p2 < 0x8000u) {
            hi = t + (p2 << 16);
            if (hi >= t && hi < 0x80000000u) {
                return hi;
            }
        }
    } else {
        /* Eq. 5: c^2 = l_r^2 + l_l^2 - 2 l_r l_l cos(gamma) = (x_r - x_l)^2 + (y_r - y_l)^2, up to 33 bits. */
        int8_t n; /* c^2 * 4^n in [2^24, 2^26) */
        uint32_t m;
        uint8_t shift;
        if (a <= DR_HYP_A_MAX && b <= DR_HYP_B_MAX) {
            uint16_t k = (uint16_t)((uint16_t)((uint16_t)(b - 1u) << 6) | a); /* a small c^2: exact */
            m = DR_TABLE_U32(dr_hyp_mant_q30, k);
            n = (int8_t)dr_hyp_exp[k];
        } else {
            uint32_t a2 = dr_mulu16(a, a);
            uint32_t r = a2 + dr_mulu16(b, b);
            n = 0;
            if (r < a2) {
                r = (r >> 2) | DR_Q30_ONE; /* c^2 >= 2^32: the 33-bit value / 4 */
                n = -1;
            }
            /* c^2 >= 2^26 reduced, rounded, to [2^24, 2^26) (relative error < 2^-24: only for |reading differences| >
             * 8192 counts, far beyond a mouse's range per sample); a smaller one moved up (no-op from 2^24). */
            while (r >= 0x4000000u) {
                r = (r + 2u) >> 2;
                --n;
            }
            /* ... and a smaller one moved up, by steps of 16, 8, 4 and 2 bits (word and byte moves, then two short
             * shifts) */
            if (r < 0x400u) {
                r <<= 16;
                n = (int8_t)(n + 8);
            }
            if (r < 0x40000u) {
                r <<= 8;
                n = (int8_t)(n + 4);
            }
            if (r < 0x400000u) {
                r <<= 4;
                n = (int8_t)(n + 2);
            }
            if (r < 0x1000000u) {
                r <<= 2;
                n = (int8_t)(n + 1);
            }
            /* m = sqrt(r / 2^24) in Q30 for r in [2^24, 2^26). Quadratic (Newton forward) interpolation in
             * dr_sqrt_q30: P(f) = T0 + f d1 + f (1 - f) / 2 (-d2), each term rounded to nearest; |error| < 4e-9
             * relative, mean -2e-10 (the cubic error term of a three-point interpolation has one sign). A Q24 result
             * would not do: a node's rounding repeats on every sample with the same readings, and so would a
             * truncation's bias. r - 2^24 is the table index (top word, 0..767) and the fraction (low word). */
            {
                uint32_t w = r - 0x1000000u;
                uint16_t i = (uint16_t)(w >> 16);
                uint16_t f = (uint16_t)(w & 0xFFFFu);
                uint32_t t0 = DR_TABLE_U32(dr_sqrt_q30, i);
                uint32_t t1 = DR_TABLE_U32(dr_sqrt_q30, i + 1u);
                uint32_t d1 = t1 - t0; /* < 2^21 */
                /* d1 f / 2^16, rounded, from d1's two words (the top one < 2^5) */
                m = t0 + dr_mul_u16_u16((uint16_t)(d1 >> 16), f) +
                    ((dr_mul_u16_u16((uint16_t)(d1 & 0xFFFFu), f) + 0x8000u) >> 16);
                if (f != 0u) {
                    /* sqrt is concave: -d2 = d1 - (t2 - t1) > 0 and < 2^13; f (1 - f) in Q16 is <= 2^14. */
                    uint16_t neg_d2 = (uint16_t)(d1 - (DR_TABLE_U32(dr_sqrt_q30, i + 2u) - t1));
                    uint16_t g = (uint16_t)((dr_mul_u16_u16(f, (uint16_t)(0u - f)) + 0x8000u) >> 16);
                    m += (uint16_t)((uint16_t)((dr_mulu16(neg_d2, g) + 0x10000u) >> 16) >> 1);
                }
            }
        }
        /* c = m * 2^-(18 + n), m in [2^30, 2^31). Eq. 6: |dtheta| = c * 2^48 / (2 pi D) in 2^-48 turn units,
         * = m * rot_mant * 2^(16 - rot_shift - 18 - n) = top32(m * rot_mant) * 2^(30 - rot_shift - n); the
         * exponent is 0..28 for every D and n (rot_shift 6..18, n -4..12). top32 < 2^31. */
        {
            /* top32(m * rot_mant), to within one unit with no bias: three 16 x 16 products. The low partial product
             * is left out; its mean (a quarter of a unit for uniform low words) is added back with the rounding half. */
            uint16_t mh = (uint16_t)(m >> 16);
            uint16_t ml = (uint16_t)(m & 0xFFFFu);
            uint16_t kh = (uint16_t)(cfg->rot_mant >> 16);
            uint32_t hl = dr_mul_u16_u16(mh, (uint16_t)(cfg->rot_mant & 0xFFFFu));
            uint32_t lh = dr_mul_u16_u16(ml, kh);
            hi = dr_mul_u16_u16(mh, kh) + (hl >> 16) + (lh >> 16) + (((hl & 0xFFFFu) + (lh & 0xFFFFu) + 0xC000u) >> 16);
        }
        shift = (uint8_t)(30 - (int8_t)cfg->rot_shift - n);
        if (shift < 16u) {
            /* the low 16 bits are the product's low bits moved up, the rest is it / 2^(16 - shift) */
            *lo16 = (uint16_t)((uint16_t)(hi & 0xFFFFu) << shift);
            shift = (uint8_t)(16u - shift); /* 1..16 */
            if (shift >= 8u) {
                hi >>= 8;
                shift = (uint8_t)(shift - 8u);
            }
            return hi >> shift; /* < 2^31 / 2: below half a turn */
        }
        *lo16 = 0u;
        /* |dtheta| / 2^16 = hi * 2^(shift - 16), below 2^31 or saturated (a few steps: hi >= 2^29 - 1) */
        while (shift > 16u && hi < 0x40000000u) {
            hi <<= 1;
            shift = (uint8_t)(shift - 1u);
        }
        if (shift == 16u && hi < 0x80000000u) {
            return hi;
        }
    }
    *saturated = 1u;
    *lo16 = 0u;
    return 0x7FFFFFFFu;
}

/* sin of a quadrant-local angle w (binary-angle units, w < 2^30), Q30: 512 intervals per quadrant, index = top
 * 9 bits of the 30, fraction = the next 21, of which the product keeps 16 and the Q24 nodes 6 more bits:
 * value = node * 2^6 + delta * f / 2^10. */
static int32_t dr_sin_quadrant_q30(uint32_t w)
{
    uint16_t i = (uint16_t)(w >> 21);
    uint32_t t0 = DR_TABLE_U32(dr_sin_q24, i);
    return (int32_t)((t0 << 6) + ((dr_mul_u16_u16((uint16_t)(DR_TABLE_U32(dr_sin_q24, i + 1u) - t0),
                                                  (uint16_t)((w >> 5) & 0xFFFFu)) +
                                   0x200u) >>
                                  10));
}

/* sin and cos of the angle within its quadrant (Q30, both >= 0); returns the quadrant (0..3). */
static uint8_t dr_sin_cos_quadrant_q30(uint32_t angle_bam32, int32_t DR_RAM *s, int32_t DR_RAM *c)
{
    uint32_t w = angle_bam32 & (DR_BAM32_QUARTER_TURN - 1u); /* angle within the quadrant */
    *s = dr_sin_quadrant_q30(w);
    /* cos = sin of the complement, (0, 2^30] */
    *c = (w == 0u) ? (int32_t)DR_Q30_ONE : dr_sin_quadrant_q30(DR_BAM32_QUARTER_TURN - w);
    return (uint8_t)(angle_bam32 >> 30);
}

/* (*x, *y) = (c, s) turned by quadrant * pi/2: the sin and cos of the whole angle from those within its quadrant. */
static void dr_quadrant_turn(uint8_t quadrant, int32_t s, int32_t c, int32_t DR_RAM *sin_q30, int32_t DR_RAM *cos_q30)
{
    switch (quadrant) {
        case 0u:
            *sin_q30 = s;
            *cos_q30 = c;
            break;
        case 1u:
            *sin_q30 = c;
            *cos_q30 = -s;
            break;
        case 2u:
            *sin_q30 = -s;
            *cos_q30 = -c;
            break;
        default:
            *sin_q30 = -c;
            *cos_q30 = s;
            break;
    }
}

void dr_sin_cos_q30(uint32_t angle_bam32, int32_t DR_RAM *sin_q30, int32_t DR_RAM *cos_q30)
{
    int32_t s;
    int32_t c;
    uint8_t quadrant = dr_sin_cos_quadrant_q30(angle_bam32, &s, &c);
    dr_quadrant_turn(quadrant, s, c, sin_q30, cos_q30);
}

/* dr_chord_gain_q30's magnitude (dr_core_internal.h). */
uint32_t dr_chord_gain_abs_q30(uint32_t p)
{
    /* k = sin(phi/2)/(phi/2) = 1 - omk(phi^2); the table is indexed by phi^2 because omk is nearly
     * linear in it (omk = phi^2/24 - phi^4/1920 + ...), so linear interpolation is accurate to ~2e-7.
     * u = phi^2 * 2^32 / pi^2 < 2^32: the table index is its top byte, the fraction the next 16 bits. */
    uint32_t u = dr_mul_u31_u31_shr30_round(p, p);
    uint8_t i = (uint8_t)(u >> 24);
    uint16_t f = (uint16_t)((u >> 8) & 0xFFFFu);
    uint32_t t0 = DR_TABLE_U32(dr_omk_q32, i);
    uint32_t d = DR_TABLE_U32(dr_omk_q32, i + 1u) - t0; /* the table is increasing */
    uint32_t omk_q32 = t0 + dr_mul_u16_u16((uint16_t)(d >> 16), f) + (dr_mul_u16_u16((uint16_t)(d & 0xFFFFu), f) >> 16);
    /* Q32 -> Q30, rounded to nearest. */
    return DR_Q30_ONE - ((omk_q32 + 2u) >> 2);
}

/* Eq. 18: theta += dtheta in 48 bits (wraps by itself), |dtheta| = mag_hi32 + mag_lo16 / 2^16 binary-angle units,
 * negative as told; dtheta_bam32 is it rounded. Returns psi = theta + dtheta / 2 with the old theta, for Eqs. 16-17.
 * The general path's; dr_step has the same lines inline (SDCC's inlining of this costs the fast step 48 cycles). */
static uint32_t dr_heading_add(dr_pose_t DR_RAM *pose, uint8_t negative, uint32_t mag_hi32, uint16_t mag_lo16,
                               int32_t dtheta_bam32)
{
    uint16_t f = pose->heading_frac_q16;
    uint32_t h = pose->heading_bam32;
    if (negative != 0u) {
        pose->heading_frac_q16 = (uint16_t)(f - mag_lo16);
        pose->heading_bam32 = h - (mag_hi32 + ((f < mag_lo16) ? 1u : 0u));
    } else {
        uint16_t g = (uint16_t)(f + mag_lo16);
        pose->heading_frac_q16 = g;
        pose->heading_bam32 = h + mag_hi32 + ((g < mag_lo16) ? 1u : 0u);
    }
    return h + (uint32_t)(dtheta_bam32 >> 1) + ((f >= 0x8000u) ? 1u : 0u);
}

/* pos += inc counts, frac16 / 2^16 more (0 <= frac16 < 2^16 before the carry), saturating at the int32
 * count limits (flagged). */
static DR_NOINLINE void dr_pos_add_parts(dr_pos_t DR_RAM *pos, int32_t whole, uint32_t frac_add,
                                         uint8_t DR_RAM *saturated)
{
    uint32_t frac = (uint32_t)pos->frac_q16 + frac_add;
    int32_t inc = whole + (int32_t)(frac >> 16); /* |inc| <= 2^17 + 1 */
    if (inc > 0 && pos->counts > INT32_MAX - inc) {
        pos->counts = INT32_MAX;
        pos->frac_q16 = 0xFFFFu;
        *saturated = 1u;
        return;
    }
    if (inc < 0 && pos->counts < INT32_MIN - inc) {
        pos->counts = INT32_MIN;
        pos->frac_q16 = 0u;
        *saturated = 1u;
        return;
    }
    pos->counts += inc;
    pos->frac_q16 = (uint16_t)(frac & 0xFFFFu);
}

/* pos += d / 2^q (q = 14 or 15), saturating at the int32 count limits (flagged). */
static DR_INLINE void dr_pos_add_q(dr_pos_t DR_RAM *pos, int32_t d, uint8_t q, uint8_t DR_RAM *saturated)
{
    int32_t whole = d >> q;                              /* floor (arithmetic shift) */
    uint32_t rem = (uint32_t)d - ((uint32_t)whole << q); /* [0, 2^q) */
    dr_pos_add_parts(pos, whole, rem << (uint8_t)(16u - q), saturated);
}

/* x / 2^2, rounded to nearest, ties to even. */
static DR_INLINE int32_t dr_shr_round2(int32_t x)
{
#if DR_ROUND_BRANCHLESS
    /* adding 1 + (bit 2) carries into bit 2 exactly when the remainder is above a half, or a half and the
     * quotient odd. |x| < 2^30. */
    return (int32_t)((uint32_t)x + 1u + (((uint32_t)x >> 2) & 1u)) >> 2;
#else
    int32_t q = x >> 2;
    uint8_t rem = (uint8_t)((uint32_t)x & 0x3u);
    if (rem > 2u || (rem == 2u && ((uint32_t)q & 1u) != 0u)) {
        ++q;
    }
    return q;
#endif
}

/* x / 2^8, rounded to nearest, ties to even (a byte move). */
static DR_INLINE int32_t dr_shr_round8(int32_t x)
{
#if DR_ROUND_BRANCHLESS
    /* as dr_shr_round2: 0x7F + (bit 8) carries into bit 8 exactly for the values to round up. |x| < 2^31 - 2^8 */
    return (int32_t)((uint32_t)x + 0x7Fu + (((uint32_t)x >> 8) & 1u)) >> 8;
#else
    int32_t q = x >> 8;
    uint8_t rem = (uint8_t)((uint32_t)x & 0xFFu);
    if (rem > 0x80u || (rem == 0x80u && ((uint32_t)q & 1u) != 0u)) {
        ++q;
    }
    return q;
#endif
}

/* The fast path's bounds: |dtheta| < pi/16 (chord-gain deficit < 1.6e-3) and |S_x| + |S_y| <= 255 for the
 * reading sums S = 2 m (then the rotated Q23 components fit int32; 127 counts per sample and mouse, 32 in/s
 * at 400 cpi and 100 Hz). */
#define DR_FAST_DTHETA_MAX_BAM32 0x08000000u
#define DR_FAST_SUM_MAX_COUNTS 255

/* Eqs. 10-15 in continuous form for |dtheta| < pi/16: 1 - k(dtheta) = phi^2/24 - phi^4/1920 + O(phi^6) (the
 * phi^6 term is < 2e-10 there), in units of 2^-25 (< 53,902: 16 bits), from q = |dtheta_bam32| / 2^11 < 2^16:
 * phi^2 / 24 * 2^25 = q2h * 0.822467 and phi^4 / 1920 * 2^25 = q2h^2 * 0.811742 * 2^-27, q2h = q^2 / 2^16. */
#define DR_OMK_C1 53901u     /* round(0.8224670334 * 2^16) */
#define DR_OMK_C2 26u        /* 0.811742 * 2^-11 * 2^16 = 25.98 */
#define DR_OMK_C4_FROM 2521u /* smallest q2h with q2h * DR_OMK_C2 >= 2^16 */
static DR_INLINE uint16_t dr_chord_deficit_q25(uint32_t dtheta_abs_bam32)
{
    /* q = bits 11-26 of |dtheta| (< 2^27): bits 11-23 from bytes 1-2, bits 24-26 from byte 3 (short shifts of
     * a word and of a byte, not an 11-step loop). */
    uint16_t q = (uint16_t)((uint16_t)((uint16_t)(dtheta_abs_bam32 >> 8) >> 3) |
                            (uint16_t)((uint16_t)(uint8_t)((uint8_t)(dtheta_abs_bam32 >> 24) << 5) << 8));
    uint16_t q2h = (uint16_t)(dr_mulu16(q, q) >> 16);
    uint16_t c = DR_OMK_C1;
    if (q2h == 0u) {
        return 0u; /* |dtheta| < 2^-13 turn: 1 - k < 2.5e-8, under one Q25 unit (the product below is 0 too) */
    }
    if (q2h >= DR_OMK_C4_FROM) { /* below, q2h * DR_OMK_C2 < 2^16: the phi^4 term is 0 at this precision */
        c = (uint16_t)(c - (uint16_t)(dr_mulu16(q2h, DR_OMK_C2) >> 16));
    }
    return (uint16_t)((dr_mul_u16_u16(q2h, c) + 0x8000u) >> 16);
}

/* k * t for a quadrant-local sin or cos t (Q24, 0 <= t <= 2^24) and 1 - k in Q25: t - t (1 - k), rounded to
 * Q23. The correction (< 1.6e-3 t) needs only t's top 16 bits: t truncated to them (a byte move; t = 2^24 is
 * taken as 0xFFFF / 2^16), half a unit of them added back through + (1 - k) / 2, so that the correction is off
 * by < (1 - k) 2^-17 (< 1.3e-8) either way, not always low. */
static DR_INLINE uint32_t dr_gain_q23(uint32_t t_q24, uint16_t omk_q25)
{
    uint16_t t_q16 = ((uint8_t)(t_q24 >> 24) != 0u) ? 0xFFFFu : (uint16_t)(t_q24 >> 8);
    uint16_t corr_q24 =
        (uint16_t)((uint16_t)((dr_mulu16(t_q16, omk_q25) + (uint32_t)(omk_q25 >> 1) + 0x10000u) >> 16) >> 1);
    return (t_q24 - corr_q24 + 1u) >> 1; /* an intermediate: to nearest, ties up */
}

/* pos += d_q16 / 2^16 for |d_q16| < 2^24 (the fast path's step: |increment| <= 256 counts), saturating at the
 * int32 count limits: only a position whose top byte is 0x7F or 0x80 can reach them, and takes the full check. */
static DR_INLINE void dr_pos_add_q16(dr_pos_t DR_RAM *pos, int32_t d_q16, uint8_t DR_RAM *saturated)
{
    uint8_t top = (uint8_t)((uint32_t)pos->counts >> 24);
    if (top == 0x7Fu || top == 0x80u) {
        dr_pos_add_parts(pos, d_q16 >> 16, (uint32_t)d_q16 & 0xFFFFu, saturated);
    } else {
        uint32_t frac = (uint32_t)pos->frac_q16 + ((uint32_t)d_q16 & 0xFFFFu);
        pos->counts += (int32_t)(int16_t)(uint16_t)((uint32_t)d_q16 >> 16) + (int32_t)(frac >> 16);
        pos->frac_q16 = (uint16_t)(frac & 0xFFFFu);
    }
}

/* Readings the fast step takes: -255..256 counts (a PS/2 mouse reports -256..255 per packet), so that sums and
 * differences are int16 and |x_r - x_l|, |y_r - y_l| <= 511. */
#define DR_FAST_READING_MAX_COUNTS 255

/* The whole step for readings within DR_FAST_READING_MAX_COUNTS, |dtheta| < pi/16 and |S_x| + |S_y| <= 255:
 * 16-bit arithmetic where the values allow it, 16 x 16 products, no 64-bit emulation on the common path.
 * Readings outside those bounds are declined (DR_STEP_FAST_DECLINED, the pose untouched) for dr_step_general(). */
static DR_NOINLINE dr_step_status_t dr_step_general(const dr_config_t DR_RAM *cfg, dr_pose_t DR_RAM *pose,
                                                    const dr_mouse_counts_t DR_RAM *left,
                                                    const dr_mouse_counts_t DR_RAM *right,
                                                    dr_step_report_t DR_RAM *report);

/* dr_step_fast's answer when the sample is the general path's: it has not touched the pose (no dr_step_status_t has
 * this bit). */
#define DR_STEP_FAST_DECLINED 0x80u

/* The fast path: readings within +-255 (256), |sum| small and |dtheta| < pi/16; DR_STEP_FAST_DECLINED otherwise. */
static dr_step_status_t dr_step_fast(const dr_config_t DR_RAM *cfg, dr_pose_t DR_RAM *pose,
                                     const dr_mouse_counts_t DR_RAM *left, const dr_mouse_counts_t DR_RAM *right,
                                     dr_step_report_t DR_RAM *report)
{
    int16_t xl = left->dx_counts;
    int16_t yl = left->dy_counts;
    int16_t xr = right->dx_counts;
    int16_t yr = right->dy_counts;
    int16_t dxd;
    int16_t dyd;
    int16_t sum_x;
    int16_t sum_y;
    uint16_t a;
    uint32_t mag_hi32 = 0u; /* |dtheta| = mag_hi32 + mag_lo16 / 2^16 binary-angle units */
    uint16_t mag_lo16 = 0u;
    uint32_t dabs; /* |dtheta| rounded to whole units (ties to even) */
    int32_t dtheta;
    uint32_t psi;
    int32_t dx_q16;
    int32_t dy_q16;
    uint8_t pose_sat = 0u;

    /* Each reading + 255 in [0, 511] (readings -255..256): one test on the OR of the four, as 511 = 0x1FF. */
    /* (unsigned 16-bit sums: with a 16-bit int, xl + 255 in int would overflow for xl > 32512) */
    if (((uint16_t)((uint16_t)xl + DR_FAST_READING_MAX_COUNTS) | (uint16_t)((uint16_t)yl + DR_FAST_READING_MAX_COUNTS) |
         (uint16_t)((uint16_t)xr + DR_FAST_READING_MAX_COUNTS) |
         (uint16_t)((uint16_t)yr + DR_FAST_READING_MAX_COUNTS)) > 0x1FFu) {
        return DR_STEP_FAST_DECLINED;
    }
    dxd = (int16_t)(xr - xl);
    dyd = (int16_t)(yr - yl);
    sum_x = (int16_t)(xl + xr);
    sum_y = (int16_t)(yl + yr);
    if ((uint16_t)((sum_x < 0) ? -sum_x : sum_x) + (uint16_t)((sum_y < 0) ? -sum_y : sum_y) >
        (uint16_t)DR_FAST_SUM_MAX_COUNTS) {
        return DR_STEP_FAST_DECLINED;
    }
    /* Eqs. 3-6 (continuous form): |dtheta| = |reading difference| * 2^48 / (2 pi D), sign of y_r - y_l. */
    a = (uint16_t)((dyd < 0) ? -dyd : dyd);
    if (a != 0u) {
        if (dxd == 0) {
            /* x_r = x_l: the difference is |y_r - y_l| exactly; times the 48-bit constant, three products. */
            uint32_t p0 = dr_mulu16(a, cfg->rot48[0]);
            uint32_t p1 = dr_mul_u16_u16(a, cfg->rot48[1]);
            uint32_t p2 = dr_mul_u16_u16(a, cfg->rot48[2]);
            if (p2 >= (DR_FAST_DTHETA_MAX_BAM32 >> 16)) {
                return DR_STEP_FAST_DECLINED; /* |dtheta| >= pi/16 (and p2 << 16 could wrap) */
            }
            mag_lo16 = (uint16_t)(p0 & 0xFFFFu);
            mag_hi32 = (p0 >> 16) + p1 + (p2 << 16);
        } else {
            /* the general path's Eq. 6 (the same bits); |dtheta| >= pi/16, saturated or not, goes to it below */
            uint8_t sat = 0u;
            mag_hi32 = dr_eq6_mag(cfg, a, (uint16_t)((dxd < 0) ? -dxd : dxd), &mag_lo16, &sat);
        }
    }
    dabs = dr_round_frac16(mag_hi32, mag_lo16);
    if (dabs >= DR_FAST_DTHETA_MAX_BAM32) { /* after the rounding: 1 - k's q must stay below 2^16 */
        return DR_STEP_FAST_DECLINED;
    }
    /* Eq. 18: theta += dtheta in 48 bits (wraps by itself); psi = theta + dtheta / 2 for Eqs. 16-17. */
    {
        uint16_t f = pose->heading_frac_q16;
        uint32_t h = pose->heading_bam32;
        if (dyd < 0) {
            dtheta = -(int32_t)dabs;
            pose->heading_frac_q16 = (uint16_t)(f - mag_lo16);
            pose->heading_bam32 = h - (mag_hi32 + ((f < mag_lo16) ? 1u : 0u));
        } else {
            uint16_t g = (uint16_t)(f + mag_lo16);
            dtheta = (int32_t)dabs;
            pose->heading_frac_q16 = g;
            pose->heading_bam32 = h + mag_hi32 + ((g < mag_lo16) ? 1u : 0u);
        }
        psi = h + (uint32_t)(dtheta >> 1) + ((f >= 0x8000u) ? 1u : 0u);
    }
    if (report != NULL) {
        report->dtheta_bam32 = dtheta;
        report->residual_x_counts = dxd;
    }
    /* Fast path of Eqs. 7-17: world displacement k R(psi) S / 2 in Q16 counts for |dtheta| < pi/16 and
     * |S_x| + |S_y| <= 255, with 16-bit products only (and three 32 x 16 ones). Written here, not called: SDCC's PIC18
     * port would nest its register saves in this frame's (the deepest stack chain), or keep an unused out-of-line
     * copy of an inline function (2.5 KB). */
    {
        /* psi rounded to 2^-27 turn: bits 31-30 the quadrant, then 9 index bits and 16 fraction bits (from its
         * words and bytes by short shifts: no 32-bit shift loop). */
        uint32_t v = psi + 16u;
        uint8_t top = (uint8_t)(v >> 24);
        uint32_t v2 = v << 2; /* the quadrant out: index bits 31-23, fraction bits 22-7 */
        uint16_t i = (uint16_t)((uint16_t)((uint16_t)(v2 >> 24) << 1) | (uint8_t)((uint8_t)(v2 >> 16) >> 7));
        uint16_t f = (uint16_t)((uint16_t)((uint16_t)(v2 >> 8) << 1) | (uint8_t)((uint8_t)v2 >> 7));
        uint32_t s0;
        uint32_t c1;
        uint32_t s_q24;
        uint32_t c_q24;
        uint16_t omk_q25;
        uint32_t ks;
        uint32_t kc;
        uint32_t k1;
        int32_t ax;
        int32_t ay;
        /* Quadrants 0-3 of psi: R(psi) = R(quadrant * pi/2) R(psi within it), and the two commute, so the quadrant's
         * turn is applied to S, exactly, before the products: bit 30 turns S by pi/2, (x, y) -> (-y, x); bit 31 by
         * pi. (|S_x| + |S_y| <= 255: no int16 overflow.) */
        if ((top & 0x40u) != 0u) {
            int16_t t = sum_x;
            sum_x = (int16_t)-sum_y;
            sum_y = t;
        }
        if ((top & 0x80u) != 0u) {
            sum_x = (int16_t)-sum_x;
            sum_y = (int16_t)-sum_y;
        }
        /* Eqs. 16-17 (the rotation by the heading): sin and cos within the quadrant, Q24, by linear interpolation in
         * dr_sin_q24 (513 nodes per quadrant: i + 1 <= 512); cos is the sine of the complement, interpolated in the
         * same interval from its other end (no special case for f = 0). Consecutive nodes differ by < 2^16: one
         * 16 x 16 product each. */
        s0 = DR_TABLE_U32(dr_sin_q24, i);
        c1 = DR_TABLE_U32(dr_sin_q24, 512u - i);
        s_q24 = s0 + ((dr_mulu16((uint16_t)(DR_TABLE_U32(dr_sin_q24, i + 1u) - s0), f) + 0x8000u) >> 16);
        c_q24 = c1 - ((dr_mulu16((uint16_t)(c1 - DR_TABLE_U32(dr_sin_q24, 511u - i)), f) + 0x8000u) >> 16);
        /* Eqs. 7-15: the chord gain k folded into sin and cos. */
        omk_q25 = dr_chord_deficit_q25(dabs);
        ks = dr_gain_q23(s_q24, omk_q25);
        kc = dr_gain_q23(c_q24, omk_q25);
        /* Within the quadrant: dx = kc Sx - ks Sy, dy = ks Sx + kc Sy (Q23 * counts of S = 2 m: the displacement in
         * Q24), as three products (k1 = (kc + ks) Sx, dx = k1 - ks (Sx + Sy), dy = k1 + kc (Sy - Sx)) modulo 2^32:
         * k1 may wrap, dx and dy fit int32 (|.| <= 255 * 2^23). */
        k1 = dr_mul_u32_s16_wrap(kc + ks, sum_x);
        ax = (int32_t)(k1 - dr_mul_u32_s16_wrap(ks, (int16_t)(sum_x + sum_y)));
        ay = (int32_t)(k1 + dr_mul_u32_s16_wrap(kc, (int16_t)(sum_y - sum_x)));
        dx_q16 = dr_shr_round8(ax);
        dy_q16 = dr_shr_round8(ay);
    }
    dr_pos_add_q16(&pose->x, dx_q16, &pose_sat);
    dr_pos_add_q16(&pose->y, dy_q16, &pose_sat);
    pose_sat = (uint8_t)(pose_sat ? (unsigned)DR_STEP_POSE_SATURATED : 0u);
    if (report != NULL) {
        report->dx_world_q14 = dr_shr_round2(dx_q16);
        report->dy_world_q14 = dr_shr_round2(dy_q16);
        report->status = pose_sat;
    }
    return pose_sat;
}

dr_step_status_t dr_step(const dr_config_t DR_RAM *cfg, dr_pose_t DR_RAM *pose, const dr_mouse_counts_t DR_RAM *left,
                         const dr_mouse_counts_t DR_RAM *right, dr_step_report_t DR_RAM *report)
{
    /* The two paths one after the other from this small frame, not the general path inside the fast one's: SDCC's
     * PIC18 port saves every register a function uses on the software stack, and the nested frames were the
     * deepest chain (docs/pic18.md). */
    dr_step_status_t status = dr_step_fast(cfg, pose, left, right, report);
    if (status == DR_STEP_FAST_DECLINED) {
        status = dr_step_general(cfg, pose, left, right, report);
    }
    return status;
}

/* The general path: any reading up to the int16 limits, any rotation (clamped below half a turn). The same equations
 * as the fast step in Q30, with 16 x 16 products and no 64-bit value. */
static DR_NOINLINE dr_step_status_t dr_step_general(const dr_config_t DR_RAM *cfg, dr_pose_t DR_RAM *pose,
                                                    const dr_mouse_counts_t DR_RAM *left,
                                                    const dr_mouse_counts_t DR_RAM *right,
                                                    dr_step_report_t DR_RAM *report)
{
    /* Eqs. 1-2: the readings (x_l, y_l), (x_r, y_r), counts, in each mouse's own axes. */
    int16_t xl = left->dx_counts;
    int16_t yl = left->dy_counts;
    int16_t xr = right->dx_counts;
    int16_t yr = right->dy_counts;
    int32_t dxd = (int32_t)xr - xl;
    int32_t dyd = (int32_t)yr - yl;
    uint8_t rot_sat = 0u;
    uint8_t pose_sat = 0u;
    uint32_t mag_hi32 = 0u; /* |dtheta| = mag_hi32 + mag_lo16 / 2^16 binary-angle units */
    uint16_t mag_lo16 = 0u;
    uint32_t dabs;
    int32_t dtheta;
    uint32_t psi;
    int32_t dx_q14;
    int32_t dy_q14;
    int32_t s_q30;
    int32_t c_q30;
    int32_t ks_q30;
    int32_t kc_q30;
    uint32_t k_q30;
    uint8_t quadrant;
    dr_step_status_t status;

    /* Eqs. 3-6: directions alpha, arc lengths l and the law of cosines give |dtheta| D as the length
     * of the difference of the two reading vectors; the continuous form needs no alpha or l. */
    if (dyd != 0) {
        mag_hi32 = dr_eq6_mag(cfg, (uint16_t)dr_u32_abs_inl(dyd), (uint16_t)dr_u32_abs_inl(dxd), &mag_lo16, &rot_sat);
    }
    dabs = dr_round_frac16(mag_hi32, mag_lo16); /* <= 2^31 */
    dtheta = (dyd < 0) ? (int32_t)(0u - dabs) : (int32_t)dabs;
    /* Eq. 18 and psi = theta + dtheta / 2: with the old heading, the world displacement is k R(psi) m, with
     * m = (sum of readings) / 2; no atan, so no quadrant is lost. */
    psi = dr_heading_add(pose, (uint8_t)(dyd < 0), mag_hi32, mag_lo16, dtheta);

    /* Eqs. 7-15: each mouse's end point on its arc of radius r = l / dtheta is its reading turned by
     * dtheta/2 and scaled by the chord gain k = sin(dtheta/2)/(dtheta/2); the centre's displacement
     * is the mean of the two, i.e. k R(dtheta/2) (mean reading). Finite at dtheta = 0 (k = 1). */
    k_q30 = dr_chord_gain_abs_q30((dabs > 0x7FFFFFFFu) ? 0x7FFFFFFFu : dabs);
    /* k sin and k cos within psi's quadrant (all >= 0, <= 2^30), then turned by the quadrant. */
    quadrant = dr_sin_cos_quadrant_q30(psi, &s_q30, &c_q30);
    dr_quadrant_turn(quadrant, (int32_t)dr_mul_u31_u31_shr30_round((uint32_t)s_q30, k_q30),
                     (int32_t)dr_mul_u31_u31_shr30_round((uint32_t)c_q30, k_q30), &ks_q30, &kc_q30);
    /* Eqs. 16-17: (Q30 * counts of S = 2 m) = displacement * 2^31; to Q14: / 2^17. |k R S| <= 2^30 * 2^16.5 < 2^47,
     * |result| <= 46341 * 2^14 < 2^30. */
    dx_q14 = dr_dot2_shr17_round(kc_q30, (int32_t)xl + xr, -ks_q30, (int32_t)yl + yr);
    dy_q14 = dr_dot2_shr17_round(ks_q30, (int32_t)xl + xr, kc_q30, (int32_t)yl + yr);
    dr_pos_add_q(&pose->x, dx_q14, 14u, &pose_sat);
    dr_pos_add_q(&pose->y, dy_q14, 14u, &pose_sat);

    status = (dr_step_status_t)((rot_sat ? (unsigned)DR_STEP_ROTATION_SATURATED : 0u) |
                                (pose_sat ? (unsigned)DR_STEP_POSE_SATURATED : 0u));
    if (report != NULL) {
        report->dtheta_bam32 = dtheta;
        report->residual_x_counts = dxd;
        report->dx_world_q14 = dx_q14;
        report->dy_world_q14 = dy_q14;
        report->status = status;
    }
    return status;
}
