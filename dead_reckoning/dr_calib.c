/* SPDX-License-Identifier: MIT */
/* dr_calib.c: calibration of the raw mouse counts and the slip / lift-off detector (docs/calibration.md). */
#include "dr_calib.h"

#include <stddef.h>

#include "dead_reckoning.h"
#include "dr_fixed.h"
#include "dr_fixed_inline.h"

/* Statement forms, which SDCC's PIC18 port compiles to an in-place negation (it copies the value first in the
 * expression form): u = |x| (int16 x, uint16 u: 32768 for INT16_MIN); a = |a| (int32 a, |a| < 2^31). */
#define DR_CALIB_ABS16_TO(u, x) \
    do { \
        (u) = (uint16_t)(x); \
        if ((x) < 0) { \
            (u) = (uint16_t)(0u - (u)); \
        } \
    } while (0)
#define DR_CALIB_ABS32_SELF(a) \
    do { \
        if ((a) < 0) { \
            (a) = -(a); \
        } \
    } while (0)
/* v = |x| + |y| of a reading (uint32 v: up to 65536; u a uint16 temporary), one operation per statement (SDCC 4.2's
 * PIC18 port drops the carry of a 32-bit sum of two 16-bit terms in one expression). */
#define DR_SLIP_MOTION_TO(v, u, x, y) \
    do { \
        DR_CALIB_ABS16_TO(u, x); \
        (v) = (u); \
        DR_CALIB_ABS16_TO(u, y); \
        (v) += (u); \
    } while (0)
/* m = |x| + |y| of two window sums (int32, |.| < 2^20; uint32 m; t an int32 temporary). */
#define DR_SLIP_L1_TO(m, t, x, y) \
    do { \
        (t) = (x); \
        DR_CALIB_ABS32_SELF(t); \
        (m) = (uint32_t)(t); \
        (t) = (y); \
        DR_CALIB_ABS32_SELF(t); \
        (m) += (uint32_t)(t); \
    } while (0)
/* The "before the window" average b (int32, >= 0: it starts at 0 and never goes below) takes motion m (uint32, m is
 * consumed): b += (16 m - b) >> 4 is b + m - ceil(b / 16), one shift; t an int32 temporary. */
#define DR_SLIP_AVERAGE_IN(b, m, t) \
    do { \
        (t) = (b); \
        (m) += (uint32_t)(t); \
        (t) += (1 << DR_SLIP_EMA_SHIFT) - 1; \
        (t) >>= DR_SLIP_EMA_SHIFT; \
        (b) = (int32_t)(m) - (t); \
    } while (0)

/* Largest coefficient magnitude accepted: 127 in Q24 (keeps M raw + carry well inside 2^47). */
#define DR_CAL_COEF_MAX_Q24 0x7F000000u
/* Smallest scale accepted: 2^-16 in Q24. */
#define DR_CAL_COEF_MIN_Q24 0x100u

/* round(unit_cpi * 2^32 / cpi_q8) = (unit_cpi / cpi) in Q24, by restoring long division (48-bit
 * dividend, one bit at a time: configuration time only). Returns 0 when the result is out of range. */
static uint8_t dr_cal_scale_q24(uint16_t unit_cpi, uint32_t cpi_q8, int32_t DR_RAM *scale_q24)
{
    uint32_t rem = 0u;
    uint32_t q = 0u;
    uint8_t i;
    for (i = 0u; i < 48u; ++i) {
        uint32_t bit = 0u;
        if (i < 16u) {
            bit = ((uint32_t)unit_cpi >> (uint8_t)(15u - i)) & 1u;
        }
        if ((q & 0x80000000u) != 0u) {
            return 0u; /* quotient beyond 32 bits */
        }
        q <<= 1;
        rem = (rem << 1) | bit; /* rem < cpi_q8 < 2^31 before the shift: fits */
        if (rem >= cpi_q8) {
            rem -= cpi_q8;
            q |= 1u;
        }
    }
    if (rem >= cpi_q8 - rem) { /* 2 rem >= divisor: round half up (configuration, not per sample) */
        if (q == 0xFFFFFFFFu) {
            return 0u;
        }
        ++q;
    }
    if (q > DR_CAL_COEF_MAX_Q24 || q < DR_CAL_COEF_MIN_Q24) {
        return 0u;
    }
    *scale_q24 = (int32_t)q;
    return 1u;
}

/* (a_q30 * b_q24) / 2^30, rounded to nearest with ties to even (the magnitude's, as dr_mul_s32_s32_shr_round gives it):
 * a Q30 sine or cosine times a Q24 scale, in Q24. |a| <= 2^30 and |b| <= DR_CAL_COEF_MAX_Q24 < 2^31: the magnitudes are
 * within dr_mul_u31_u31_shr30_round's range and the result below 2^31. That product is the chord gain's too, so an
 * on-chip image links no 32 x 32 product of its own for this (the assembly primitive where DR_MUL_U16_ASM = 1). */
static int32_t dr_cal_mul_q30(int32_t a_q30, int32_t b_q24)
{
    uint32_t m = dr_mul_u31_u31_shr30_round(dr_u32_abs_inl(a_q30), dr_u32_abs_inl(b_q24));
    return ((a_q30 < 0) != (b_q24 < 0)) ? -(int32_t)m : (int32_t)m;
}

dr_cal_status_t dr_cal_init(dr_cal_t DR_RAM *cal, const dr_cal_params_t *p)
{
    uint8_t i;
    if (p->unit_cpi == 0u) {
        return DR_CAL_E_UNIT_CPI;
    }
    for (i = 0u; i < 2u; ++i) {
        const dr_cal_mouse_params_t *m = &p->mouse[i];
        if (m->cpi_x_q8 < DR_CAL_CPI_Q8_MIN || m->cpi_x_q8 > DR_CAL_CPI_Q8_MAX || m->cpi_y_q8 < DR_CAL_CPI_Q8_MIN ||
            m->cpi_y_q8 > DR_CAL_CPI_Q8_MAX) {
            return DR_CAL_E_CPI_RANGE;
        }
    }
    for (i = 0u; i < 2u; ++i) {
        const dr_cal_mouse_params_t *m = &p->mouse[i];
        int32_t kx;
        int32_t ky;
        int32_t s_q30;
        int32_t c_q30;
        if (dr_cal_scale_q24(p->unit_cpi, m->cpi_x_q8, &kx) == 0u ||
            dr_cal_scale_q24(p->unit_cpi, m->cpi_y_q8, &ky) == 0u) {
            return DR_CAL_E_SCALE_RANGE;
        }
        /* M = unit_cpi R(yaw - pair_yaw) diag(1 / cpi_x, 1 / cpi_y). */
        dr_sin_cos_q30(m->yaw_bam32 - p->pair_yaw_bam32, &s_q30, &c_q30);
        cal->m_q24[i][0] = dr_cal_mul_q30(c_q30, kx);
        cal->m_q24[i][1] = -dr_cal_mul_q30(s_q30, ky);
        cal->m_q24[i][2] = dr_cal_mul_q30(s_q30, kx);
        cal->m_q24[i][3] = dr_cal_mul_q30(c_q30, ky);
    }
    return DR_CAL_OK;
}

void dr_cal_init_identity(dr_cal_t DR_RAM *cal)
{
    uint8_t i;
    for (i = 0u; i < 2u; ++i) {
        cal->m_q24[i][0] = (int32_t)1 << DR_CAL_COEF_SHIFT;
        cal->m_q24[i][1] = 0;
        cal->m_q24[i][2] = 0;
        cal->m_q24[i][3] = (int32_t)1 << DR_CAL_COEF_SHIFT;
    }
}

void dr_cal_state_reset(dr_cal_state_t DR_RAM *st)
{
    st->carry_q24[0][0] = 0;
    st->carry_q24[0][1] = 0;
    st->carry_q24[1][0] = 0;
    st->carry_q24[1][1] = 0;
}

/* DR_MUL_U16_ASM = 1: dr_cal_apply is the assembly in dead_reckoning/pic18/dr_cal_pic18.asm (SDCC's PIC18 port), which
 * reads these structures at fixed offsets, checked here; the C below is its reference, bit for bit. */
typedef char dr_cal_layout_for_asm[(sizeof(int32_t) == 4u && sizeof(dr_cal_t) == 32u && sizeof(dr_cal_state_t) == 16u &&
                                    sizeof(dr_mouse_counts_t) == 4u && offsetof(dr_mouse_counts_t, dy_counts) == 2u)
                                       ? 1
                                       : -1];

#if !defined(DR_MUL_U16_ASM)
dr_cal_apply_status_t dr_cal_apply(const dr_cal_t DR_RAM *cal, dr_cal_state_t DR_RAM *st,
                                   const dr_mouse_counts_t DR_RAM *raw_left, const dr_mouse_counts_t DR_RAM *raw_right,
                                   dr_mouse_counts_t DR_RAM *out_left, dr_mouse_counts_t DR_RAM *out_right)
{
    /* All four readings first, so that out may alias raw. */
    int16_t ra = raw_left->dx_counts;
    int16_t rb = raw_left->dy_counts;
    int16_t rx = raw_right->dx_counts;
    int16_t ry = raw_right->dy_counts;
    const int32_t DR_RAM *m = cal->m_q24[0];
    int32_t DR_RAM *carry_q24 = st->carry_q24[0];
    dr_mouse_counts_t DR_RAM *out = out_left;
    uint32_t a;
    uint32_t b;
    uint32_t lo;
    uint32_t m1;
    uint32_t hi;
    uint32_t m3;
    uint32_t top;
    int32_t q;
    uint16_t ua = 0u; /* |ra|, |rb| (32768 for INT16_MIN) and their bytes: set for each mouse in the loop */
    uint16_t ub = 0u;
    uint8_t r0 = 0u;
    uint8_t r1 = 0u;
    uint8_t s0 = 0u;
    uint8_t s1 = 0u;
    uint8_t a0;
    uint8_t a1;
    uint8_t a2;
    uint8_t a3;
    uint8_t b0;
    uint8_t b1;
    uint8_t b2;
    uint8_t b3;
    uint8_t r2;
    uint8_t j;
    uint8_t sat = 0u;
    /* Axis j (mouse j / 2): sum = m[0] ra + m[1] rb + carry (Q24), rounded to a whole count (nearest, ties to even)
     * and clamped to int16, the remainder carried. Written for an 8-bit machine with an 8 x 8 multiplier (the
     * PIC18's MULWF, which SDCC emits for a product of two uint8_t): m[0] ra = (+-m[0]) |ra|, and the bytes of the
     * two's-complement word of +-m[0] times those of |ra|, each product added to the accumulator of its byte weight
     * (at most four 16-bit products each: no overflow); a word w of a negative coefficient stands for w - 2^32: less
     * |ra| at 2^32. The high byte of |ra| is 0 for a reading below 256 in magnitude: its four products are skipped.
     * Everything at 2^16 and above is summed modulo 2^32 in hi, which holds floor(sum / 2^16) exactly
     * (|sum| < 2^47); hi as int32 is that value (two's complement). One operation per statement where widths mix:
     * SDCC 4.2's PIC18 port drops carries in some mixed-width expressions. (>> of a negative value is the
     * arithmetic shift: dr_fixed.c checks it at compile time.) */
    for (j = 0u; j < 4u; ++j) {
        if (j == 2u) {
            ra = rx;
            rb = ry;
            m = cal->m_q24[1];
            carry_q24 = st->carry_q24[1];
            out = out_right;
        }
        if ((j & 1u) == 0u) {
            DR_CALIB_ABS16_TO(ua, ra);
            DR_CALIB_ABS16_TO(ub, rb);
            r0 = (uint8_t)(ua & 0xFFu);
            r1 = (uint8_t)(ua >> 8);
            s0 = (uint8_t)(ub & 0xFFu);
            s1 = (uint8_t)(ub >> 8);
        }
        a = (uint32_t)m[0];
        b = (uint32_t)m[1];
        if (ra < 0) {
            a = 0u - a;
        }
        if (rb < 0) {
            b = 0u - b;
        }
        a0 = (uint8_t)(a & 0xFFu);
        a1 = (uint8_t)((a >> 8) & 0xFFu);
        a2 = (uint8_t)((a >> 16) & 0xFFu);
        a3 = (uint8_t)(a >> 24);
        b0 = (uint8_t)(b & 0xFFu);
        b1 = (uint8_t)((b >> 8) & 0xFFu);
        b2 = (uint8_t)((b >> 16) & 0xFFu);
        b3 = (uint8_t)(b >> 24);
        lo = (uint16_t)(a0 * r0);
        lo += (uint16_t)(b0 * s0);
        m1 = (uint16_t)(a1 * r0);
        m1 += (uint16_t)(b1 * s0);
        hi = (uint16_t)(a2 * r0);
        hi += (uint16_t)(b2 * s0);
        m3 = (uint16_t)(a3 * r0);
        m3 += (uint16_t)(b3 * s0);
        top = 0u;
        if (r1 != 0u) {
            m1 += (uint16_t)(a0 * r1);
            hi += (uint16_t)(a1 * r1);
            m3 += (uint16_t)(a2 * r1);
            top += (uint16_t)(a3 * r1);
        }
        if (s1 != 0u) {
            m1 += (uint16_t)(b0 * s1);
            hi += (uint16_t)(b1 * s1);
            m3 += (uint16_t)(b2 * s1);
            top += (uint16_t)(b3 * s1);
        }
        if (a3 >= 0x80u) {
            top -= ua;
        }
        if (b3 >= 0x80u) {
            top -= ub;
        }
        /* The weights 2^8, 2^24 and 2^32 into lo (2^0) and hi (2^16), and the carried remainder. */
        m1 <<= 8; /* < 2^26: lo stays below 2^27 */
        lo += m1;
        m3 <<= 8;
        hi += m3;
        top <<= 16;
        hi += top;
        q = *carry_q24;
        lo += (uint16_t)((uint32_t)q & 0xFFFFu);
        q >>= 16;
        hi += (uint32_t)q;
        hi += lo >> 16;
        /* The sum is hi * 2^16 + (lo & 0xFFFF): q = floor(sum / 2^24) = hi >> 8, remainder r = (hi & 0xFF) * 2^16 +
         * (lo & 0xFFFF) in [0, 2^24). r > 2^23, or r = 2^23 with q odd: q + 1 and the remainder r - 2^24. */
        r2 = (uint8_t)(hi & 0xFFu);
        lo &= 0xFFFFu;
        q = (int32_t)hi;
        q >>= 8;
        lo |= (uint32_t)r2 << 16;
        if (r2 > 0x80u || (r2 == 0x80u && ((uint16_t)lo != 0u || ((uint8_t)q & 1u) != 0u))) {
            ++q;
            lo |= 0xFF000000u; /* r - 2^24 in [-2^23, 0), two's complement */
        }
        *carry_q24 = (int32_t)lo;
        if (q > INT16_MAX) {
            q = INT16_MAX;
            sat = 1u;
        } else if (q < INT16_MIN) {
            q = INT16_MIN;
            sat = 1u;
        }
        if ((j & 1u) == 0u) {
            out->dx_counts = (int16_t)q;
        } else {
            out->dy_counts = (int16_t)q;
        }
        m += 2;
        ++carry_q24;
    }
    return (dr_cal_apply_status_t)((sat != 0u) ? (unsigned)DR_CAL_APPLY_SATURATED : 0u);
}
#endif /* !DR_MUL_U16_ASM */

/* ---- Slip / lift-off detector ------------------------------------------------------------------ */

void dr_slip_config_default(dr_slip_config_t DR_RAM *cfg)
{
    cfg->window_log2 = 3u;
    cfg->residual_floor_counts = 16u;
    cfg->residual_rel_shift = 5u;
    cfg->still_floor_counts = 2u;
    cfg->still_ratio_shift = 4u;
    cfg->clear_samples = 8u;
    cfg->lateral_gain_q16 = 0;
    cfg->rigid_projection = 1u;
}

void dr_slip_state_reset(dr_slip_state_t DR_RAM *st)
{
    /* Every member is an integer, and all-bits-zero is 0: the empty window, normal mode. */
    uint8_t DR_RAM *p = (uint8_t DR_RAM *)st;
    uint16_t i;
    for (i = 0u; i < (uint16_t)sizeof(dr_slip_state_t); ++i) {
        p[i] = 0u;
    }
}

/* Judges mouse `still` (0 left, 1 right), which has just gone still, with the other's motion over the window
 * other_now: 1 = lift-off (it was moving and the other one kept its motion), 2 = a manoeuvre. The motion before
 * the window is scaled to a window of 2^window_log2 samples. Out of line: it runs once per episode. */
static uint8_t dr_slip_onset(const dr_slip_config_t DR_RAM *cfg, const dr_slip_state_t DR_RAM *st, uint8_t still,
                             uint32_t other_now)
{
    uint32_t other_before = ((uint32_t)st->before_q4[1u - still] << cfg->window_log2) >> 4;
    uint32_t still_before = ((uint32_t)st->before_q4[still] << cfg->window_log2) >> 4;
    uint32_t diff = (other_now > other_before) ? other_now - other_before : other_before - other_now;
    if (diff <= (other_before >> DR_SLIP_ONSET_TOL_SHIFT) &&
        still_before > (uint32_t)cfg->still_floor_counts + (other_now >> cfg->still_ratio_shift)) {
        return 1u;
    }
    return 2u;
}

/* The trusted mouse's y + K x (sign = +1) or y - K x (sign = -1), K = cfg->lateral_gain_q16 (Q16): K x rounded to
 * nearest, ties to even, the sum clamped to int16 (*sat set when it had to be). K = kh 2^16 + kl (kh = K >> 16 signed, kl the low
 * word), so K x = kh x 2^16 + kl x: two 16 x 16 products; |kh x| <= 2^30, |kl x| < 2^31. Out of line: degraded
 * mode only. */
static int16_t dr_slip_synth_y(const dr_slip_config_t DR_RAM *cfg, int16_t x, int16_t y, int8_t sign,
                               uint8_t DR_RAM *sat)
{
    int32_t k_q16 = cfg->lateral_gain_q16;
    int32_t p = dr_mul_u16_s16((uint16_t)((uint32_t)k_q16 & 0xFFFFu), x);
    uint16_t frac = (uint16_t)((uint32_t)p & 0xFFFFu);
    int32_t q = dr_mul_s16_s16((int16_t)(k_q16 >> 16), x) + (int32_t)(int16_t)(p >> 16); /* floor(K x / 2^16) */
    if (frac > 0x8000u || (frac == 0x8000u && ((uint32_t)q & 1u) != 0u)) {
        ++q;
    }
    q = (sign > 0) ? (int32_t)y + q : (int32_t)y - q; /* |q| <= 2^30 + 1 */
    if (q > INT16_MAX) {
        *sat = 1u;
        return INT16_MAX;
    }
    if (q < INT16_MIN) {
        *sat = 1u;
        return INT16_MIN;
    }
    return (int16_t)q;
}

/* One function on purpose: with its mode choice and its output as inline steps the PIC18 build (SDCC) is slower
 * and larger, and the pipeline's worst case is the firmware's CPU budget (docs/pic18.md, "Functions kept whole"). */
dr_slip_flags_t dr_slip_step(const dr_slip_config_t DR_RAM *cfg, dr_slip_state_t DR_RAM *st,
                             const dr_mouse_counts_t DR_RAM *left, const dr_mouse_counts_t DR_RAM *right,
                             dr_mouse_counts_t DR_RAM *use_left, dr_mouse_counts_t DR_RAM *use_right)
{
    /* The newest sample and the oldest of the window; the window's sums with the newest included. */
    int16_t lx = left->dx_counts;
    int16_t ly = left->dy_counts;
    int16_t rx = right->dx_counts;
    int16_t ry = right->dy_counts;
    uint8_t mask = (uint8_t)((1u << cfg->window_log2) - 1u);
    uint8_t idx = st->idx;
    uint8_t old;
    dr_slip_slot_t DR_RAM *slot = &st->slot[idx];
    int32_t xl;
    int32_t xr;
    int32_t yl;
    int32_t yr;
    uint32_t pl;
    uint32_t pr;
    uint32_t ml;
    uint32_t mr;
    uint32_t v;
    uint16_t u;
    int32_t t;
    uint8_t still_l;
    uint8_t still_r;
    uint8_t res_flag;
    uint8_t sat = 0u;
    dr_slip_flags_t flags = 0u;
    dr_slip_flags_t trust = 0u;
    dr_slip_flags_t mode;

    slot->left.dx_counts = lx;
    slot->left.dy_counts = ly;
    slot->right.dx_counts = rx;
    slot->right.dy_counts = ry;
    xl = st->x_l_sum + lx;
    xr = st->x_r_sum + rx;
    yl = st->y_l_sum + ly;
    yr = st->y_r_sum + ry;
    DR_SLIP_MOTION_TO(v, u, lx, ly);
    pl = st->path_l_sum + v;
    DR_SLIP_MOTION_TO(v, u, rx, ry);
    pr = st->path_r_sum + v;
    if (st->filled < mask) {
        ++st->filled;
        st->idx = (uint8_t)((idx + 1u) & mask);
        st->x_l_sum = xl;
        st->x_r_sum = xr;
        st->y_l_sum = yl;
        st->y_r_sum = yr;
        st->path_l_sum = pl;
        st->path_r_sum = pr;
        use_left->dx_counts = 0;
        use_left->dy_counts = 0;
        use_right->dx_counts = 0;
        use_right->dy_counts = 0;
        return (dr_slip_flags_t)DR_SLIP_PRIMING;
    }
    old = (uint8_t)((idx + 1u) & mask); /* the oldest of the N samples now held */
    slot = &st->slot[old];
    lx = slot->left.dx_counts;
    ly = slot->left.dy_counts;
    rx = slot->right.dx_counts;
    ry = slot->right.dy_counts;

    /* The tests, on the whole window (the oldest sample and the N - 1 after it). */
    DR_SLIP_L1_TO(ml, t, xl, yl);
    DR_SLIP_L1_TO(mr, t, xr, yr);
    t = xr - xl; /* the residual: sum of x_r - x_l */
    DR_CALIB_ABS32_SELF(t);
    v = (uint32_t)t;
    res_flag = (uint8_t)((v > (uint32_t)cfg->residual_floor_counts + ((ml + mr) >> cfg->residual_rel_shift)) ? 1u : 0u);
    /* A mouse can be still only if it moved less than the other (mr >> shift <= mr): that test first, it skips
     * the shift loop. */
    still_l = (uint8_t)((ml < mr && ml + cfg->still_floor_counts < (mr >> cfg->still_ratio_shift) &&
                         pl <= (pr >> DR_SLIP_STILL_PATH_SHIFT))
                            ? 1u
                            : 0u);
    still_r = (uint8_t)((mr < ml && mr + cfg->still_floor_counts < (ml >> cfg->still_ratio_shift) &&
                         pr <= (pl >> DR_SLIP_STILL_PATH_SHIFT))
                            ? 1u
                            : 0u);
    mode = st->mode;
    /* A lift-off's latch outlives flicker until degraded mode ends. */
    if (still_l == 0u) {
        if (mode == 0u || st->still_latch[0] != 1u) {
            st->still_latch[0] = 0u;
        }
    } else if (st->still_latch[0] == 0u) {
        st->still_latch[0] = dr_slip_onset(cfg, st, 0u, mr);
    }
    if (still_r == 0u) {
        if (mode == 0u || st->still_latch[1] != 1u) {
            st->still_latch[1] = 0u;
        }
    } else if (st->still_latch[1] == 0u) {
        st->still_latch[1] = dr_slip_onset(cfg, st, 1u, ml);
    }
    if (res_flag) {
        flags = (dr_slip_flags_t)DR_SLIP_RESIDUAL;
    }
    if (still_l != 0u && st->still_latch[0] == 1u) {
        flags |= (dr_slip_flags_t)DR_SLIP_LIFT_LEFT;
        trust = (dr_slip_flags_t)DR_SLIP_DEGRADED_RIGHT_ONLY;
    } else if (still_r != 0u && st->still_latch[1] == 1u) {
        flags |= (dr_slip_flags_t)DR_SLIP_LIFT_RIGHT;
        trust = (dr_slip_flags_t)DR_SLIP_DEGRADED_LEFT_ONLY;
    } else if (res_flag) {
        if (mode != 0u) {
            trust = mode; /* keep the mouse chosen when the episode began */
        } else {
            t = xl;
            DR_CALIB_ABS32_SELF(t);
            v = (uint32_t)t;
            t = xr;
            DR_CALIB_ABS32_SELF(t);
            trust = (dr_slip_flags_t)((v >= (uint32_t)t) ? DR_SLIP_DEGRADED_LEFT_ONLY : DR_SLIP_DEGRADED_RIGHT_ONLY);
        }
    }
    if (trust != 0u) {
        mode = trust;
        st->clean_run = 0u;
    } else if (mode != 0u) {
        if (st->clean_run < 255u) {
            ++st->clean_run;
        }
        if (st->clean_run >= cfg->clear_samples) {
            mode = 0u;
        }
    }
    st->mode = mode;

    /* The oldest sample out, with the distrusted mouse replaced by the rigid-body reading. */
    if (mode == (dr_slip_flags_t)DR_SLIP_DEGRADED_LEFT_ONLY) {
        use_left->dx_counts = lx;
        use_left->dy_counts = ly;
        use_right->dx_counts = lx;
        use_right->dy_counts = dr_slip_synth_y(cfg, lx, ly, -1, &sat);
    } else if (mode == (dr_slip_flags_t)DR_SLIP_DEGRADED_RIGHT_ONLY) {
        use_right->dx_counts = rx;
        use_right->dy_counts = ry;
        use_left->dx_counts = rx;
        use_left->dy_counts = dr_slip_synth_y(cfg, rx, ry, 1, &sat);
    } else if (cfg->rigid_projection != 0u) {
        /* Both x = (x_l + x_r) / 2, the odd count carried: the sum of x over time is kept exactly. sum in
         * [-65536, 65535]: half fits int16. */
        t = lx;
        t += rx;
        t += st->half_carry;
        st->half_carry = (uint8_t)((uint32_t)t & 1u);
        t >>= 1;
        use_left->dx_counts = (int16_t)t;
        use_left->dy_counts = ly;
        use_right->dx_counts = (int16_t)t;
        use_right->dy_counts = ry;
    } else {
        use_left->dx_counts = lx;
        use_left->dy_counts = ly;
        use_right->dx_counts = rx;
        use_right->dy_counts = ry;
    }
    flags |= mode;
    if (sat) {
        flags |= (dr_slip_flags_t)DR_SLIP_SYNTH_SATURATED;
    }

    /* Drop the oldest sample from the sums; its slot takes the next one. It joins the "before the window"
     * average. */
    st->x_l_sum = xl - lx;
    st->x_r_sum = xr - rx;
    st->y_l_sum = yl - ly;
    st->y_r_sum = yr - ry;
    DR_SLIP_MOTION_TO(v, u, lx, ly);
    st->path_l_sum = pl - v;
    DR_SLIP_AVERAGE_IN(st->before_q4[0], v, xl);
    DR_SLIP_MOTION_TO(v, u, rx, ry);
    st->path_r_sum = pr - v;
    DR_SLIP_AVERAGE_IN(st->before_q4[1], v, xr);
    st->idx = old;
    return flags;
}
