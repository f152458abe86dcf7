/* SPDX-License-Identifier: MIT */
/* dr_calib.c: calibration of the raw mouse counts and the slip / lift-off detector (docs/calibration.md). */
#include "dr_calib.h"

#include <stddef.h>

#include "dead_reckoning.h"
#include "dr_fixed.h"
#include "dr_fixed_inline.h"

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

/* (a_q30 * b_q24) / 2^30, rounded: a Q30 sine or cosine times a Q24 scale, in Q24. */
static int32_t dr_cal_mul_q30(int32_t a_q30, int32_t b_q24)
{
    uint8_t ovf = 0u; /* |a| <= 2^30, |b| < 2^31: the result is below 2^31 */
    return dr_mul_s32_s32_shr_round(a_q30, b_q24, 30u, &ovf);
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
        if (dr_cal_scale_q24(p->unit_cpi, m->cpi_x_q8, &kx) == 0u || dr_cal_scale_q24(p->unit_cpi, m->cpi_y_q8, &ky) == 0u) {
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

/* a * ra + b * rb + carry in Q24, rounded to a whole count (nearest, ties to even); the remainder goes back to
 * *carry. Written for a 16-bit machine: each Q24 coefficient is split into its signed top and unsigned bottom 16 bits,
 * so the 47-bit products are four 16 x 16 ones, summed as hi * 2^16 + lo; every shift is by a constant number of
 * bytes. (>> of a negative value is the arithmetic shift: dr_fixed.c checks it at compile time.) */
static DR_INLINE int16_t dr_cal_axis(int32_t a_q24, int32_t b_q24, int16_t ra, int16_t rb, int32_t DR_RAM *carry_q24, uint8_t DR_RAM *sat)
{
    /* |a|, |b| < 127 * 2^24: the tops are below 2^15 in magnitude, each top product below 2^30. */
    int32_t hi = dr_mul_s16_s16((int16_t)(a_q24 >> 16), ra) + dr_mul_s16_s16((int16_t)(b_q24 >> 16), rb);
    int32_t p = dr_mul_u16_s16((uint16_t)((uint32_t)a_q24 & 0xFFFFu), ra);
    uint32_t lo = (uint32_t)p & 0xFFFFu;
    uint32_t r;
    int32_t q;
    hi += p >> 16;
    p = dr_mul_u16_s16((uint16_t)((uint32_t)b_q24 & 0xFFFFu), rb);
    hi += p >> 16;
    lo += (uint32_t)p & 0xFFFFu;
    p = *carry_q24;
    hi += p >> 16;
    lo += (uint32_t)p & 0xFFFFu;
    hi += (int32_t)(lo >> 16); /* the sum is hi * 2^16 + (lo & 0xFFFF), |sum| < 2^48: hi fits int32 */
    /* q = floor(sum / 2^24), r = sum - q * 2^24 in [0, 2^24). */
    q = hi >> 8;
    r = (((uint32_t)hi & 0xFFu) << 16) | (lo & 0xFFFFu);
    if (r > 0x800000u || (r == 0x800000u && ((uint32_t)q & 1u) != 0u)) {
        ++q;
        *carry_q24 = (int32_t)r - 0x1000000L; /* in [-2^23, 0) */
    } else {
        *carry_q24 = (int32_t)r; /* in [0, 2^23] */
    }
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

dr_cal_apply_status_t dr_cal_apply(const dr_cal_t DR_RAM *cal, dr_cal_state_t DR_RAM *st, const dr_mouse_counts_t DR_RAM *raw_left,
                                   const dr_mouse_counts_t DR_RAM *raw_right, dr_mouse_counts_t DR_RAM *out_left,
                                   dr_mouse_counts_t DR_RAM *out_right)
{
    uint8_t sat = 0u;
    const dr_mouse_counts_t DR_RAM *in[2];
    dr_mouse_counts_t DR_RAM *out[2];
    dr_mouse_counts_t tmp[2];
    uint8_t i;
    in[0] = raw_left;
    in[1] = raw_right;
    out[0] = out_left;
    out[1] = out_right;
    for (i = 0u; i < 2u; ++i) {
        const int32_t DR_RAM *m = cal->m_q24[i];
        tmp[i].dx_counts = dr_cal_axis(m[0], m[1], in[i]->dx_counts, in[i]->dy_counts, &st->carry_q24[i][0], &sat);
        tmp[i].dy_counts = dr_cal_axis(m[2], m[3], in[i]->dx_counts, in[i]->dy_counts, &st->carry_q24[i][1], &sat);
    }
    /* Written last so that out may alias raw. */
    dr_mouse_counts_copy_inl(out[0], &tmp[0]);
    dr_mouse_counts_copy_inl(out[1], &tmp[1]);
    return (dr_cal_apply_status_t)(sat ? (unsigned)DR_CAL_APPLY_SATURATED : 0u);
}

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

void dr_slip_state_reset(dr_slip_state_t DR_RAM *st)
{
    uint8_t i;
    for (i = 0u; i < DR_SLIP_WINDOW_MAX; ++i) {
        st->left[i].dx_counts = 0;
        st->left[i].dy_counts = 0;
        st->right[i].dx_counts = 0;
        st->right[i].dy_counts = 0;
    }
    st->residual_sum = 0;
    st->x_l_sum = 0;
    st->x_r_sum = 0;
    st->y_l_sum = 0;
    st->y_r_sum = 0;
    st->path_l_sum = 0u;
    st->path_r_sum = 0u;
    st->before_q4[0] = 0;
    st->before_q4[1] = 0;
    st->still_latch[0] = 0u;
    st->still_latch[1] = 0u;
    st->idx = 0u;
    st->filled = 0u;
    st->clean_run = 0u;
    st->half_carry = 0u;
    st->mode = 0u;
}

/* |dx| + |dy| of one reading, counts (<= 65536). */
static DR_INLINE uint32_t dr_slip_motion(const dr_mouse_counts_t DR_RAM *m)
{
    return dr_u32_abs_inl(m->dx_counts) + dr_u32_abs_inl(m->dy_counts);
}

/* |sum x| + |sum y| over the window: the mouse's displacement (L1), counts. */
static DR_INLINE uint32_t dr_slip_window_motion(int32_t x_sum, int32_t y_sum)
{
    return dr_u32_abs_inl(x_sum) + dr_u32_abs_inl(y_sum);
}

/* The motion before the window, scaled to a window of 2^window_log2 samples, counts. */
static DR_INLINE uint32_t dr_slip_before(const dr_slip_state_t DR_RAM *st, uint8_t mouse, uint8_t window_log2)
{
    return ((uint32_t)st->before_q4[mouse] << window_log2) >> 4;
}

/* Judges a mouse that has just gone still: 1 = lift-off (it was moving and the other one kept its
 * motion), 2 = a manoeuvre. */
static DR_INLINE uint8_t dr_slip_onset(const dr_slip_config_t DR_RAM *cfg, const dr_slip_state_t DR_RAM *st, uint8_t still, uint32_t other_now)
{
    uint8_t other = (uint8_t)(1u - still);
    uint32_t other_before = dr_slip_before(st, other, cfg->window_log2);
    uint32_t still_before = dr_slip_before(st, still, cfg->window_log2);
    uint32_t diff = (other_now > other_before) ? other_now - other_before : other_before - other_now;
    if (diff <= (other_before >> DR_SLIP_ONSET_TOL_SHIFT) &&
        still_before > (uint32_t)cfg->still_floor_counts + (other_now >> cfg->still_ratio_shift)) {
        return 1u;
    }
    return 2u;
}

/* v clamped to int16; sets *sat when it had to. */
static DR_INLINE int16_t dr_slip_to_s16(int32_t v, uint8_t DR_RAM *sat)
{
    if (v > INT16_MAX) {
        *sat = 1u;
        return INT16_MAX;
    }
    if (v < INT16_MIN) {
        *sat = 1u;
        return INT16_MIN;
    }
    return (int16_t)v;
}

/* K * x in counts (K Q16), rounded. */
static DR_INLINE int32_t dr_slip_gain(int32_t k_q16, int16_t x)
{
    uint8_t ovf = 0u; /* |K| < 2^31, |x| <= 2^15: < 2^30 after the shift */
    return dr_mul_s32_s32_shr_round(k_q16, x, 16u, &ovf);
}

dr_slip_flags_t dr_slip_step(const dr_slip_config_t DR_RAM *cfg, dr_slip_state_t DR_RAM *st, const dr_mouse_counts_t DR_RAM *left,
                             const dr_mouse_counts_t DR_RAM *right, dr_mouse_counts_t DR_RAM *use_left, dr_mouse_counts_t DR_RAM *use_right)
{
    uint8_t n = (uint8_t)(1u << cfg->window_log2);
    uint8_t mask = (uint8_t)(n - 1u);
    uint8_t old;
    dr_mouse_counts_t ol;
    dr_mouse_counts_t orr;
    uint32_t thr;
    uint32_t ml;
    uint32_t mr;
    uint8_t still[2];
    uint8_t i;
    uint8_t lift_l;
    uint8_t lift_r;
    uint8_t res_flag;
    uint8_t sat = 0u;
    dr_slip_flags_t flags = 0u;
    dr_slip_flags_t trust = 0u;

    /* The newest sample into the window. */
    dr_mouse_counts_copy_inl(&st->left[st->idx], left);
    dr_mouse_counts_copy_inl(&st->right[st->idx], right);
    st->residual_sum += (int32_t)right->dx_counts - (int32_t)left->dx_counts;
    st->x_l_sum += left->dx_counts;
    st->x_r_sum += right->dx_counts;
    st->y_l_sum += left->dy_counts;
    st->y_r_sum += right->dy_counts;
    st->path_l_sum += dr_slip_motion(left);
    st->path_r_sum += dr_slip_motion(right);
    if (st->filled < (uint8_t)(n - 1u)) {
        ++st->filled;
        st->idx = (uint8_t)((st->idx + 1u) & mask);
        use_left->dx_counts = 0;
        use_left->dy_counts = 0;
        use_right->dx_counts = 0;
        use_right->dy_counts = 0;
        return (dr_slip_flags_t)DR_SLIP_PRIMING;
    }
    old = (uint8_t)((st->idx + 1u) & mask); /* the oldest of the N samples now held */
    dr_mouse_counts_copy_inl(&ol, &st->left[old]);
    dr_mouse_counts_copy_inl(&orr, &st->right[old]);

    /* The tests, on the whole window (the oldest sample and the N - 1 after it). */
    ml = dr_slip_window_motion(st->x_l_sum, st->y_l_sum);
    mr = dr_slip_window_motion(st->x_r_sum, st->y_r_sum);
    thr = (uint32_t)cfg->residual_floor_counts + ((ml + mr) >> cfg->residual_rel_shift);
    res_flag = (uint8_t)((dr_u32_abs_inl(st->residual_sum) > thr) ? 1u : 0u);
    still[0] = (uint8_t)((ml + cfg->still_floor_counts < (mr >> cfg->still_ratio_shift) &&
                          st->path_l_sum <= (st->path_r_sum >> DR_SLIP_STILL_PATH_SHIFT)) ? 1u : 0u);
    still[1] = (uint8_t)((mr + cfg->still_floor_counts < (ml >> cfg->still_ratio_shift) &&
                          st->path_r_sum <= (st->path_l_sum >> DR_SLIP_STILL_PATH_SHIFT)) ? 1u : 0u);
    for (i = 0u; i < 2u; ++i) {
        if (still[i] == 0u) {
            if (st->mode == 0u || st->still_latch[i] != 1u) {
                st->still_latch[i] = 0u; /* a lift-off's latch outlives flicker until degraded mode ends */
            }
        } else if (st->still_latch[i] == 0u) {
            st->still_latch[i] = dr_slip_onset(cfg, st, i, (i == 0u) ? mr : ml);
        }
    }
    lift_l = (uint8_t)((still[0] != 0u && st->still_latch[0] == 1u) ? 1u : 0u);
    lift_r = (uint8_t)((still[1] != 0u && st->still_latch[1] == 1u) ? 1u : 0u);
    if (res_flag) {
        flags |= (dr_slip_flags_t)DR_SLIP_RESIDUAL;
    }
    if (lift_l) {
        flags |= (dr_slip_flags_t)DR_SLIP_LIFT_LEFT;
        trust = (dr_slip_flags_t)DR_SLIP_DEGRADED_RIGHT_ONLY;
    } else if (lift_r) {
        flags |= (dr_slip_flags_t)DR_SLIP_LIFT_RIGHT;
        trust = (dr_slip_flags_t)DR_SLIP_DEGRADED_LEFT_ONLY;
    } else if (res_flag) {
        if (st->mode != 0u) {
            trust = st->mode; /* keep the mouse chosen when the episode began */
        } else {
            trust = (dr_slip_flags_t)((dr_u32_abs_inl(st->x_l_sum) >= dr_u32_abs_inl(st->x_r_sum)) ? DR_SLIP_DEGRADED_LEFT_ONLY
                                                                                           : DR_SLIP_DEGRADED_RIGHT_ONLY);
        }
    }
    if (trust != 0u) {
        st->mode = trust;
        st->clean_run = 0u;
    } else if (st->mode != 0u) {
        if (st->clean_run < 255u) {
            ++st->clean_run;
        }
        if (st->clean_run >= cfg->clear_samples) {
            st->mode = 0u;
        }
    }

    /* The oldest sample out, with the distrusted mouse replaced by the rigid-body reading. */
    if (st->mode == (dr_slip_flags_t)DR_SLIP_DEGRADED_LEFT_ONLY) {
        dr_mouse_counts_copy_inl(use_left, &ol);
        use_right->dx_counts = ol.dx_counts;
        use_right->dy_counts = dr_slip_to_s16((int32_t)ol.dy_counts - dr_slip_gain(cfg->lateral_gain_q16, ol.dx_counts), &sat);
    } else if (st->mode == (dr_slip_flags_t)DR_SLIP_DEGRADED_RIGHT_ONLY) {
        dr_mouse_counts_copy_inl(use_right, &orr);
        use_left->dx_counts = orr.dx_counts;
        use_left->dy_counts = dr_slip_to_s16((int32_t)orr.dy_counts + dr_slip_gain(cfg->lateral_gain_q16, orr.dx_counts), &sat);
    } else if (cfg->rigid_projection != 0u) {
        /* Both x = (x_l + x_r) / 2, the odd count carried: the sum of x over time is kept exactly. */
        int32_t sum = (int32_t)ol.dx_counts + (int32_t)orr.dx_counts + (int32_t)st->half_carry;
        int32_t half = dr_s32_asr_inl(sum, 1u);
        st->half_carry = (uint8_t)(sum - 2 * half);
        dr_mouse_counts_copy_inl(use_left, &ol);
        dr_mouse_counts_copy_inl(use_right, &orr);
        use_left->dx_counts = (int16_t)half; /* sum in [-65536, 65535]: half fits int16 */
        use_right->dx_counts = (int16_t)half;
    } else {
        dr_mouse_counts_copy_inl(use_left, &ol);
        dr_mouse_counts_copy_inl(use_right, &orr);
    }
    flags |= st->mode;
    if (sat) {
        flags |= (dr_slip_flags_t)DR_SLIP_SYNTH_SATURATED;
    }

    /* Drop the oldest sample from the sums; its slot takes the next one. */
    st->residual_sum -= (int32_t)orr.dx_counts - (int32_t)ol.dx_counts;
    st->x_l_sum -= ol.dx_counts;
    st->x_r_sum -= orr.dx_counts;
    st->y_l_sum -= ol.dy_counts;
    st->y_r_sum -= orr.dy_counts;
    st->path_l_sum -= dr_slip_motion(&ol);
    st->path_r_sum -= dr_slip_motion(&orr);
    /* The dropped sample joins the "before the window" average. */
    st->before_q4[0] += dr_s32_asr_inl((int32_t)(dr_slip_motion(&ol) << 4) - st->before_q4[0], DR_SLIP_EMA_SHIFT);
    st->before_q4[1] += dr_s32_asr_inl((int32_t)(dr_slip_motion(&orr) << 4) - st->before_q4[1], DR_SLIP_EMA_SHIFT);
    st->idx = old;
    return flags;
}
