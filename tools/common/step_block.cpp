// SPDX-License-Identifier: MIT
// The core's step over a block in two passes, scalar and AVX2 (step_block.hpp). The AVX2 form is dr_step's fast
// path (dead_reckoning/dead_reckoning.c: dr_step, dr_eq6_sqrt_fast, dr_displacement_fast_q16) written for 8 samples
// at once, operation for operation; a sample outside the fast path, and the last n % 8, go through the core itself.
#include "step_block.hpp"

#include <cstdlib>
#include <cstring>
#include <memory>

#include "dr_tables.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define DR_STEP_BLOCK_X86 1
#endif

namespace drtool::stepblock {

namespace {

std::uint64_t to_u64(dr_u64_t v) { return (static_cast<std::uint64_t>(v.hi) << 32) | v.lo; }
std::uint64_t eq6_u64(const dr_config_t& cfg, std::int32_t dx, std::int32_t dy, std::uint8_t* sat) {
    dr_u64_t d;
    dr_eq6_dtheta_bam48(&cfg, dx, dy, &d, sat);
    return to_u64(d);
}

// One sample through the core from the heading `heading48` (modulo 2^48) and the position 0: its displacement (Q16
// counts, exact for a step that starts at 0).
void step_one(const dr_config_t& cfg, const Rows& r, std::size_t i, std::uint64_t heading48, std::int64_t& dx, std::int64_t& dy) {
    dr_pose_t p;
    dr_pose_reset(&p);
    p.heading_bam32 = static_cast<std::uint32_t>(heading48 >> 16);
    p.heading_frac_q16 = static_cast<std::uint16_t>(heading48 & 0xFFFFu);
    const dr_mouse_counts_t l{r.left_dx[i], r.left_dy[i]};
    const dr_mouse_counts_t rr{r.right_dx[i], r.right_dy[i]};
    (void)dr_step(&cfg, &p, &l, &rr, nullptr);
    dx = static_cast<std::int64_t>(p.x.counts) * 65536 + p.x.frac_q16;
    dy = static_cast<std::int64_t>(p.y.counts) * 65536 + p.y.frac_q16;
}

std::uint64_t abs64(std::int64_t v) { return v < 0 ? 0u - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v); }

// Sample i's heading change (2^-48 turn, modulo 2^48) by dr_eq6_dtheta_bam48, as dr_step applies it; counts its
// saturation and residual into h.
std::uint64_t dtheta_one(const dr_config_t& cfg, const Rows& r, std::size_t i, Headings& h) {
    const std::int32_t dx = static_cast<std::int32_t>(r.right_dx[i]) - r.left_dx[i];
    const std::int32_t dy = static_cast<std::int32_t>(r.right_dy[i]) - r.left_dy[i];
    std::uint8_t sat = 0;
    const std::uint64_t d = eq6_u64(cfg, dx, dy, &sat) & kMask48;
    if (sat != 0) ++h.saturated;
    const std::int32_t ad = std::abs(dx);
    if (ad > h.max_abs_residual) h.max_abs_residual = ad;
    return d;
}

// Samples from..n-1 scalar: prefix48 is the heading change from the block's start to sample `from`.
void heading_changes_scalar(const dr_config_t& cfg, const Rows& r, const Scratch& s, std::size_t from, std::uint64_t prefix48,
                            Headings& h) {
    for (std::size_t i = from; i < r.n; ++i) {
        s.dtheta48[i] = prefix48;
        s.dtheta32[i] = 0;
        s.fast[i] = 0;
        prefix48 = (prefix48 + dtheta_one(cfg, r, i, h)) & kMask48;
    }
    h.sum48 = prefix48;
}

void add_displacement(Displacements& d, std::int64_t dx, std::int64_t dy) {
    d.dx_q16 += dx;
    d.dy_q16 += dy;
    d.abs_dx_q16 += abs64(dx);
    d.abs_dy_q16 += abs64(dy);
}

bool same_config(const dr_config_t& a, const dr_config_t& b) {
    return a.baseline_counts == b.baseline_counts && a.rot_mant == b.rot_mant && a.rot_shift == b.rot_shift &&
           a.rot48[0] == b.rot48[0] && a.rot48[1] == b.rot48[1] && a.rot48[2] == b.rot48[2];
}

void build_dtheta_table(DthetaTable& t, const dr_config_t& cfg) {
    constexpr std::uint32_t kFastMax = 0x08000000u;  // dr_step's |dtheta_bam32| bound (pi/16)
    int box = 127;
    for (int b = 0; b <= DthetaTable::kMaxB; ++b) {
        for (int dy = -128; dy <= 127; ++dy) {
            std::uint8_t sat = 0, sat32 = 0;
            const std::uint64_t v = eq6_u64(cfg, b, dy, &sat) & kMask48;
            const std::int32_t d32 = dr_eq6_dtheta_bam32(&cfg, b, dy, &sat32);
            const std::uint64_t round_up = static_cast<std::uint32_t>(d32) - static_cast<std::uint32_t>(v >> 16);
            t.e[static_cast<unsigned>(b) * 256u + (static_cast<unsigned>(dy) & 0xFFu)] = v | (round_up << 48);
            const std::uint32_t mag = d32 < 0 ? 0u - static_cast<std::uint32_t>(d32) : static_cast<std::uint32_t>(d32);
            const int ady = dy < 0 ? -dy : dy;
            if ((sat != 0 || mag >= kFastMax) && ady <= box) box = ady - 1;
        }
    }
    t.box_dy = box;
    t.cfg = cfg;
}

#if defined(DR_STEP_BLOCK_X86)

#define DR_AVX2 __attribute__((target("avx2")))

// dr_hyp_exp as 32-bit entries: a gather reads 4 bytes, and the byte table's last entries would read past its end.
struct HypExp32 {
    std::int32_t v[DR_HYP_TABLE_SIZE];
    HypExp32() {
        for (unsigned k = 0; k < DR_HYP_TABLE_SIZE; ++k) v[k] = dr_hyp_exp[k];
    }
};
const HypExp32& hyp_exp32() {
    static const HypExp32 t;
    return t;
}

DR_AVX2 inline __m256i gather(const std::uint32_t* t, __m256i idx) {
    return _mm256_i32gather_epi32(reinterpret_cast<const int*>(t), idx, 4);
}
DR_AVX2 inline __m256i k32(std::uint32_t v) { return _mm256_set1_epi32(static_cast<int>(v)); }
DR_AVX2 inline __m256i load8(const std::int16_t* p) {
    return _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
// a <= b as unsigned 32-bit lanes (all ones / zero)
DR_AVX2 inline __m256i le_u32(__m256i a, __m256i b) { return _mm256_cmpeq_epi32(_mm256_min_epu32(a, b), a); }
DR_AVX2 inline __m256i sel(__m256i mask, __m256i if_set, __m256i if_clear) { return _mm256_blendv_epi8(if_clear, if_set, mask); }
// dr_mul_u32_u32_top32 per lane (a, b < 2^32)
DR_AVX2 inline __m256i top32(__m256i a, std::uint32_t b) {
    const __m256i lo16 = k32(0xFFFFu);
    const __m256i ah = _mm256_srli_epi32(a, 16);
    const __m256i al = _mm256_and_si256(a, lo16);
    const __m256i bh = k32(b >> 16);
    const __m256i bl = k32(b & 0xFFFFu);
    const __m256i hl = _mm256_mullo_epi32(ah, bl);
    const __m256i lh = _mm256_mullo_epi32(al, bh);
    const __m256i mid = _mm256_add_epi32(_mm256_add_epi32(_mm256_and_si256(hl, lo16), _mm256_and_si256(lh, lo16)), k32(0xC000u));
    __m256i r = _mm256_mullo_epi32(ah, bh);
    r = _mm256_add_epi32(r, _mm256_srli_epi32(hl, 16));
    r = _mm256_add_epi32(r, _mm256_srli_epi32(lh, 16));
    return _mm256_add_epi32(r, _mm256_srli_epi32(mid, 16));
}

// The fast path's |dtheta| of 8 samples (dr_step up to the rounding of dabs): hi32 + lo16 / 2^16 binary-angle units,
// and the lanes that take the fast path (all ones).
struct Dtheta8 {
    __m256i hi, lo16, dabs, fast, dyd, dxd, sum_x, sum_y;
};
DR_AVX2 inline Dtheta8 dtheta8(const dr_config_t& cfg, const Rows& r, std::size_t i) {
    const __m256i xl = load8(r.left_dx + i), yl = load8(r.left_dy + i);
    const __m256i xr = load8(r.right_dx + i), yr = load8(r.right_dy + i);
    const __m256i zero = _mm256_setzero_si256();
    const __m256i lo16 = k32(0xFFFFu);
    Dtheta8 o;
    // readings -255..256: reading + 255 in [0, 511] (as unsigned)
    const __m256i c255 = k32(255u), c511 = k32(511u);
    __m256i ok = le_u32(_mm256_add_epi32(xl, c255), c511);
    ok = _mm256_and_si256(ok, le_u32(_mm256_add_epi32(yl, c255), c511));
    ok = _mm256_and_si256(ok, le_u32(_mm256_add_epi32(xr, c255), c511));
    ok = _mm256_and_si256(ok, le_u32(_mm256_add_epi32(yr, c255), c511));
    o.dxd = _mm256_sub_epi32(xr, xl);
    o.dyd = _mm256_sub_epi32(yr, yl);
    o.sum_x = _mm256_add_epi32(xl, xr);
    o.sum_y = _mm256_add_epi32(yl, yr);
    ok = _mm256_and_si256(ok, le_u32(_mm256_add_epi32(_mm256_abs_epi32(o.sum_x), _mm256_abs_epi32(o.sum_y)), c255));
    // outside the fast path a lane computes with a = b = 1, so that every table index stays in range
    const __m256i one = k32(1u);
    const __m256i a = sel(ok, _mm256_abs_epi32(o.dyd), one);
    const __m256i b = sel(ok, _mm256_abs_epi32(o.dxd), one);
    const __m256i a_zero = _mm256_cmpeq_epi32(a, zero);
    const __m256i b_zero = _mm256_cmpeq_epi32(b, zero);
    // x_r = x_l: |y_r - y_l| times the 48-bit constant, three products
    const __m256i p0 = _mm256_mullo_epi32(a, k32(cfg.rot48[0]));
    const __m256i p1 = _mm256_mullo_epi32(a, k32(cfg.rot48[1]));
    const __m256i p2 = _mm256_mullo_epi32(a, k32(cfg.rot48[2]));
    const __m256i ok_b0 = _mm256_cmpgt_epi32(k32(0x08000000u >> 16), p2);  // p2 < 2^11 (p2 < 2^25: signed compare)
    const __m256i hi_b0 = _mm256_add_epi32(_mm256_add_epi32(_mm256_srli_epi32(p0, 16), p1), _mm256_slli_epi32(p2, 16));
    const __m256i lo_b0 = _mm256_and_si256(p0, lo16);
    // otherwise dr_eq6_sqrt_fast: the exact small roots, or the normalised square and the quadratic interpolation
    const __m256i small = _mm256_andnot_si256(b_zero, _mm256_and_si256(le_u32(a, k32(DR_HYP_A_MAX)), le_u32(b, k32(DR_HYP_B_MAX))));
    const __m256i k = sel(small, _mm256_or_si256(_mm256_slli_epi32(_mm256_sub_epi32(b, one), 6), a), zero);
    // Each branch's gathers only when a lane needs them (a curvy drive's samples are nearly all small roots).
    const __m256i rooted = _mm256_andnot_si256(_mm256_or_si256(a_zero, b_zero), ok);
    const bool any_small = _mm256_testz_si256(_mm256_and_si256(small, rooted), _mm256_and_si256(small, rooted)) == 0;
    const bool any_sqrt = _mm256_testz_si256(_mm256_andnot_si256(small, rooted), _mm256_andnot_si256(small, rooted)) == 0;
    __m256i m_small = zero, n_small = zero;
    if (any_small) {
        m_small = gather(dr_hyp_mant_q30, k);
        n_small = _mm256_i32gather_epi32(hyp_exp32().v, k, 4);
    }
    // a^2 + b^2 < 2^19 (0 when a = b = 0, taken as 1: that lane's value is not used)
    __m256i rr = _mm256_max_epu32(_mm256_add_epi32(_mm256_mullo_epi32(a, a), _mm256_mullo_epi32(b, b)), one);
    __m256i n = zero;
    {
        __m256i c = _mm256_cmpgt_epi32(k32(0x400u), rr);
        rr = sel(c, _mm256_slli_epi32(rr, 16), rr);
        n = _mm256_add_epi32(n, _mm256_and_si256(c, k32(8u)));
        c = _mm256_cmpgt_epi32(k32(0x40000u), rr);
        rr = sel(c, _mm256_slli_epi32(rr, 8), rr);
        n = _mm256_add_epi32(n, _mm256_and_si256(c, k32(4u)));
        c = _mm256_cmpgt_epi32(k32(0x400000u), rr);
        rr = sel(c, _mm256_slli_epi32(rr, 4), rr);
        n = _mm256_add_epi32(n, _mm256_and_si256(c, k32(2u)));
        c = _mm256_cmpgt_epi32(k32(0x1000000u), rr);
        rr = sel(c, _mm256_slli_epi32(rr, 2), rr);
        n = _mm256_add_epi32(n, _mm256_and_si256(c, k32(1u)));
    }
    __m256i m_sqrt = zero;
    if (any_sqrt) {
        const __m256i w = _mm256_sub_epi32(rr, k32(0x1000000u));
        const __m256i ti = _mm256_srli_epi32(w, 16);
        const __m256i f = _mm256_and_si256(w, lo16);
        const __m256i t0 = gather(dr_sqrt_q30, ti);
        const __m256i t1 = gather(dr_sqrt_q30 + 1, ti);
        const __m256i t2 = gather(dr_sqrt_q30 + 2, ti);
        const __m256i d1 = _mm256_sub_epi32(t1, t0);
        __m256i v = _mm256_add_epi32(t0, _mm256_mullo_epi32(_mm256_srli_epi32(d1, 16), f));
        v = _mm256_add_epi32(v, _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(d1, lo16), f), k32(0x8000u)), 16));
        // f = 0 adds 0 here (g = 0), as the core's skipped term
        const __m256i neg_d2 = _mm256_and_si256(_mm256_sub_epi32(d1, _mm256_sub_epi32(t2, t1)), lo16);
        const __m256i nf = _mm256_and_si256(_mm256_sub_epi32(zero, f), lo16);
        const __m256i g = _mm256_and_si256(_mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(f, nf), k32(0x8000u)), 16), lo16);
        const __m256i t = _mm256_and_si256(_mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(neg_d2, g), k32(0x10000u)), 16), lo16);
        m_sqrt = _mm256_add_epi32(v, _mm256_srli_epi32(t, 1));
    }
    const __m256i m = sel(small, m_small, m_sqrt);
    n = sel(small, n_small, n);
    const __m256i p = top32(m, cfg.rot_mant);
    const __m256i shift = _mm256_sub_epi32(k32(30u - cfg.rot_shift), n);  // may be negative
    const __m256i ok_shift = _mm256_cmpgt_epi32(k32(16u), shift);          // and shift >= 0:
    const __m256i shift_ok = _mm256_and_si256(ok_shift, _mm256_cmpgt_epi32(shift, k32(0xFFFFFFFFu)));
    const __m256i sh = _mm256_and_si256(shift, shift_ok);
    const __m256i lo_sq = _mm256_and_si256(_mm256_sllv_epi32(_mm256_and_si256(p, lo16), sh), lo16);
    const __m256i hi_sq = _mm256_srlv_epi32(p, _mm256_sub_epi32(k32(16u), sh));
    o.hi = sel(b_zero, hi_b0, hi_sq);
    o.lo16 = sel(b_zero, lo_b0, lo_sq);
    ok = _mm256_and_si256(ok, _mm256_or_si256(a_zero, sel(b_zero, ok_b0, shift_ok)));  // a = 0: no rotation
    o.hi = _mm256_andnot_si256(a_zero, o.hi);
    o.lo16 = _mm256_andnot_si256(a_zero, o.lo16);
    // dr_round_frac16, and |dtheta| < pi/16 after the rounding
    o.dabs = _mm256_add_epi32(o.hi, _mm256_srli_epi32(_mm256_add_epi32(_mm256_add_epi32(o.lo16, k32(0x7FFFu)), _mm256_and_si256(o.hi, one)), 16));
    ok = _mm256_and_si256(ok, _mm256_cmpgt_epi32(k32(0x08000000u), o.dabs));  // dabs < 2^27 (and not >= 2^31)
    ok = _mm256_and_si256(ok, _mm256_cmpgt_epi32(o.dabs, k32(0xFFFFFFFFu)));
    o.fast = ok;
    return o;
}

// The block's running heading change (all four 64-bit lanes equal) advanced over one group of 8 samples: stores
// each sample's start (the prefix before it, modulo 2^48) and dtheta_bam32. v_lo, v_hi: samples 0-3 and 4-7.
DR_AVX2 inline void store_group(const Scratch& s, std::size_t i, __m256i v_lo, __m256i v_hi, __m256i d32, __m256i& run) {
    __m256i a = _mm256_add_epi64(v_lo, _mm256_slli_si256(v_lo, 8));
    a = _mm256_add_epi64(a, _mm256_shuffle_epi32(_mm256_permute2x128_si256(a, a, 0x08), 0xEE));
    __m256i b = _mm256_add_epi64(v_hi, _mm256_slli_si256(v_hi, 8));
    b = _mm256_add_epi64(b, _mm256_shuffle_epi32(_mm256_permute2x128_si256(b, b, 0x08), 0xEE));
    a = _mm256_add_epi64(a, run);
    b = _mm256_add_epi64(b, _mm256_permute4x64_epi64(a, 0xFF));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(s.dtheta48 + i), _mm256_sub_epi64(a, v_lo));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(s.dtheta48 + i + 4), _mm256_sub_epi64(b, v_hi));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(s.dtheta32 + i), d32);
    run = _mm256_permute4x64_epi64(b, 0xFF);
}

// The low 32 bits of 4 + 4 64-bit lanes as 8 lanes, in order.
DR_AVX2 inline __m256i low32(__m256i lo, __m256i hi) {
    return _mm256_permute4x64_epi64(_mm256_castps_si256(_mm256_shuffle_ps(_mm256_castsi256_ps(lo), _mm256_castsi256_ps(hi), 0x88)), 0xD8);
}

// Samples i..i+7 by dtheta8 (any readings): the lanes outside the fast path through the core.
DR_AVX2 void heading_group(const dr_config_t& cfg, const Rows& r, const Scratch& s, std::size_t i, Headings& h, __m256i& max_res,
                           __m256i& run) {
    const Dtheta8 d = dtheta8(cfg, r, i);
    max_res = _mm256_max_epi32(max_res, _mm256_abs_epi32(d.dxd));
    // 48-bit |dtheta| = hi * 2^16 + lo16, negated for y_r < y_l, modulo 2^48
    const __m256i mask48 = _mm256_set1_epi64x(static_cast<long long>(kMask48));
    const __m256i neg = _mm256_cmpgt_epi32(_mm256_setzero_si256(), d.dyd);
    const __m256i m_lo = _mm256_add_epi64(_mm256_slli_epi64(_mm256_cvtepu32_epi64(_mm256_castsi256_si128(d.hi)), 16),
                                          _mm256_cvtepu32_epi64(_mm256_castsi256_si128(d.lo16)));
    const __m256i m_hi = _mm256_add_epi64(_mm256_slli_epi64(_mm256_cvtepu32_epi64(_mm256_extracti128_si256(d.hi, 1)), 16),
                                          _mm256_cvtepu32_epi64(_mm256_extracti128_si256(d.lo16, 1)));
    const __m256i neg_lo = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(neg));
    const __m256i neg_hi = _mm256_cvtepi32_epi64(_mm256_extracti128_si256(neg, 1));
    __m256i v_lo = _mm256_and_si256(sel(neg_lo, _mm256_sub_epi64(_mm256_setzero_si256(), m_lo), m_lo), mask48);
    __m256i v_hi = _mm256_and_si256(sel(neg_hi, _mm256_sub_epi64(_mm256_setzero_si256(), m_hi), m_hi), mask48);
    const __m256i d32 = sel(neg, _mm256_sub_epi32(_mm256_setzero_si256(), d.dabs), d.dabs);
    const unsigned fast = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(d.fast)));
    for (unsigned l = 0; l < 8; ++l) s.fast[i + l] = static_cast<std::uint8_t>((fast >> l) & 1u);
    if (fast != 0xFFu) {
        // the lanes outside the fast path: the core's own function (which also says whether they saturate)
        alignas(32) std::uint64_t v[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(v), v_lo);
        _mm256_store_si256(reinterpret_cast<__m256i*>(v + 4), v_hi);
        for (unsigned l = 0; l < 8; ++l) {
            if (((fast >> l) & 1u) == 0) v[l] = dtheta_one(cfg, r, i + l, h);
        }
        v_lo = _mm256_load_si256(reinterpret_cast<const __m256i*>(v));
        v_hi = _mm256_load_si256(reinterpret_cast<const __m256i*>(v + 4));
    }
    store_group(s, i, v_lo, v_hi, d32, run);
}

// Entries t[ix[0..3]] as 4 64-bit lanes.
DR_AVX2 inline __m256i entries4(const std::uint64_t* t, const std::uint16_t* ix) {
    const __m128i a = _mm_set_epi64x(static_cast<long long>(t[ix[1]]), static_cast<long long>(t[ix[0]]));
    const __m128i b = _mm_set_epi64x(static_cast<long long>(t[ix[3]]), static_cast<long long>(t[ix[2]]));
    return _mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1);
}

DR_AVX2 Headings heading_changes_avx2(const dr_config_t& cfg, const Rows& r, const Scratch& s) {
    const DthetaTable& t = dtheta_table(cfg);
    Headings h;
    const std::size_t n8 = r.n & ~std::size_t{7};
    __m256i max_res = _mm256_setzero_si256();
    __m256i max_b = _mm256_setzero_si256();
    __m256i run = _mm256_setzero_si256();
    // the box (step_block.hpp, DthetaTable), by saturating 16-bit arithmetic: a lane whose readings wrap int16 in a
    // sum or difference is outside it
    const __m256i lim_s = _mm256_set1_epi16(255), lim_b = _mm256_set1_epi16(DthetaTable::kMaxB);
    const __m256i lim_dy = _mm256_set1_epi16(static_cast<short>(t.box_dy < 0 ? 0 : t.box_dy));
    const bool any_box = t.box_dy >= 0;
    const std::uint64_t all_fast = 0x0101010101010101u;
    std::size_t i = 0;
    for (; i + 16 <= n8; i += 16) {
        const __m256i xl = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.left_dx + i));
        const __m256i yl = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.left_dy + i));
        const __m256i xr = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.right_dx + i));
        const __m256i yr = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.right_dy + i));
        const __m256i sabs = _mm256_adds_epu16(_mm256_abs_epi16(_mm256_adds_epi16(xl, xr)), _mm256_abs_epi16(_mm256_adds_epi16(yl, yr)));
        const __m256i b = _mm256_abs_epi16(_mm256_subs_epi16(xr, xl));
        const __m256i dy = _mm256_subs_epi16(yr, yl);
        const __m256i out = _mm256_or_si256(_mm256_or_si256(_mm256_subs_epu16(sabs, lim_s), _mm256_subs_epu16(b, lim_b)),
                                            _mm256_subs_epu16(_mm256_abs_epi16(dy), lim_dy));
        if (!any_box || !_mm256_testz_si256(out, out)) {
            heading_group(cfg, r, s, i, h, max_res, run);
            heading_group(cfg, r, s, i + 8, h, max_res, run);
            continue;
        }
        max_b = _mm256_max_epu16(max_b, b);
        alignas(32) std::uint16_t ix[16];
        _mm256_store_si256(reinterpret_cast<__m256i*>(ix),
                           _mm256_or_si256(_mm256_slli_epi16(b, 8), _mm256_and_si256(dy, _mm256_set1_epi16(0xFF))));
        for (std::size_t g = 0; g < 16; g += 8) {
            const __m256i e_lo = entries4(t.e, ix + g);
            const __m256i e_hi = entries4(t.e, ix + g + 4);
            // dtheta_bam32 = bits 16..47 + the rounding bit 48
            const __m256i d32 = low32(_mm256_add_epi64(_mm256_srli_epi64(e_lo, 16), _mm256_srli_epi64(e_lo, 48)),
                                      _mm256_add_epi64(_mm256_srli_epi64(e_hi, 16), _mm256_srli_epi64(e_hi, 48)));
            std::memcpy(s.fast + i + g, &all_fast, 8);
            // bit 48 (and the carries above it) are outside the prefix's 48 bits
            store_group(s, i + g, e_lo, e_hi, d32, run);
        }
    }
    for (; i < n8; i += 8) heading_group(cfg, r, s, i, h, max_res, run);
    alignas(32) std::int32_t mr[8];
    alignas(32) std::uint16_t mb[16];
    _mm256_store_si256(reinterpret_cast<__m256i*>(mr), max_res);
    _mm256_store_si256(reinterpret_cast<__m256i*>(mb), max_b);
    for (int l = 0; l < 8; ++l) {
        if (mr[l] > h.max_abs_residual) h.max_abs_residual = mr[l];
    }
    for (int l = 0; l < 16; ++l) {
        if (mb[l] > h.max_abs_residual) h.max_abs_residual = mb[l];
    }
    const std::uint64_t prefix = static_cast<std::uint64_t>(_mm256_extract_epi64(run, 0)) & kMask48;
    heading_changes_scalar(cfg, r, s, n8, prefix, h);
    return h;
}

// dr_gain_q23 per lane; oh = (1 - k) / 2 + 2^16, its rounding terms
DR_AVX2 inline __m256i gain_q23(__m256i t_q24, __m256i omk_q25, __m256i oh) {
    const __m256i t_q16 = _mm256_min_epu32(_mm256_srli_epi32(t_q24, 8), k32(0xFFFFu));
    // (t_q16 (1 - k) + oh) < 2^32: its >> 16 is 16-bit, then >> 1
    const __m256i corr = _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(t_q16, omk_q25), oh), 17);
    return _mm256_srli_epi32(_mm256_add_epi32(_mm256_sub_epi32(t_q24, corr), k32(1u)), 1);
}
// dr_shr_round8 per lane (arithmetic)
DR_AVX2 inline __m256i shr_round8(__m256i x) {
    return _mm256_srai_epi32(_mm256_add_epi32(_mm256_add_epi32(x, k32(0x7Fu)), _mm256_and_si256(_mm256_srli_epi32(x, 8), k32(1u))), 8);
}
DR_AVX2 inline void add_i32_as_i64(__m256i v, __m256i& sum) {
    sum = _mm256_add_epi64(sum, _mm256_add_epi64(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(v)), _mm256_cvtepi32_epi64(_mm256_extracti128_si256(v, 1))));
}
DR_AVX2 inline void add_u32_as_u64(__m256i v, __m256i& sum) {
    sum = _mm256_add_epi64(sum, _mm256_add_epi64(_mm256_cvtepu32_epi64(_mm256_castsi256_si128(v)), _mm256_cvtepu32_epi64(_mm256_extracti128_si256(v, 1))));
}

// The rows at byte offsets a and b of the sin/cos table as the two halves of a vector.
DR_AVX2 inline __m256i two_rows(const SinCosTable& t, std::uint32_t a, std::uint32_t b) {
    const char* p = reinterpret_cast<const char*>(t.e);
    return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_load_si128(reinterpret_cast<const __m128i*>(p + a))),
                                   _mm_load_si128(reinterpret_cast<const __m128i*>(p + b)), 1);
}

DR_AVX2 Displacements displacements_avx2(const dr_config_t& cfg, const Rows& r, const Scratch& s, std::uint64_t heading48) {
    const SinCosTable& sc = sin_cos_table();
    Displacements out;
    const std::size_t n8 = r.n & ~std::size_t{7};
    __m256i sdx = _mm256_setzero_si256(), sdy = _mm256_setzero_si256();
    __m256i adx = _mm256_setzero_si256(), ady = _mm256_setzero_si256();
    const __m256i lo16 = k32(0xFFFFu), half = k32(0x8000u), one = k32(1u);
    // psi + 16 = bits 16..47 of (heading + 2^15 + 16 * 2^16) + dtheta / 2 (Eqs. 16-17 and dr_displacement_fast_q16's
    // rounding): heading_bam32 + (heading_frac_q16 >= 2^15) + 16
    const __m256i base = _mm256_set1_epi64x(static_cast<long long>(heading48 + 0x8000u + (std::uint64_t{16} << 16)));
    const std::uint64_t all_fast = 0x0101010101010101u;
    std::size_t i = 0;
    while (i < n8) {
        // 32-bit sums: |displacement| < 2^23 (Q16) on the fast path, so 128 groups of 8 fit
        const std::size_t chunk_end = (n8 - i > 1024) ? i + 1024 : n8;
        __m256i cdx = _mm256_setzero_si256(), cdy = _mm256_setzero_si256();
        __m256i cax = _mm256_setzero_si256(), cay = _mm256_setzero_si256();
        for (; i < chunk_end; i += 8) {
            std::uint64_t fb;
            std::memcpy(&fb, s.fast + i, 8);
            __m256i lanes = _mm256_set1_epi32(-1);
            if (fb != all_fast) {
                for (unsigned l = 0; l < 8; ++l) {
                    if (s.fast[i + l] != 0) continue;
                    std::int64_t dx = 0, dy = 0;
                    step_one(cfg, r, i + l, heading48 + s.dtheta48[i + l], dx, dy);
                    add_displacement(out, dx, dy);
                }
                if (fb == 0) continue;
                lanes = _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(s.fast + i))));
            }
            const __m256i p_lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.dtheta48 + i));
            const __m256i p_hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.dtheta48 + i + 4));
            const __m256i d32 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.dtheta32 + i));
            const __m256i v = _mm256_add_epi32(low32(_mm256_srli_epi64(_mm256_add_epi64(p_lo, base), 16), _mm256_srli_epi64(_mm256_add_epi64(p_hi, base), 16)),
                                               _mm256_srai_epi32(d32, 1));
            __m256i sx = _mm256_add_epi32(load8(r.left_dx + i), load8(r.right_dx + i));
            __m256i sy = _mm256_add_epi32(load8(r.left_dy + i), load8(r.right_dy + i));
            // dr_displacement_fast_q16: index (bits 29..21 of v) and fraction (bits 20..5)
            const __m256i f = _mm256_and_si256(_mm256_srli_epi32(v, 5), lo16);
            alignas(32) std::uint32_t ti[8];  // byte offsets of the rows: index * 16
            _mm256_store_si256(reinterpret_cast<__m256i*>(ti), _mm256_and_si256(_mm256_srli_epi32(v, 17), k32(0x1FF0u)));
            {
                // quadrant (bits 31..30): (x, y) -> (y, x) for bit 30, then x negated for bit 30 != bit 31, y for bit 31
                const __m256i v1 = _mm256_slli_epi32(v, 1);
                const __m256 swap = _mm256_castsi256_ps(v1);
                const __m256i tx = _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(sx), _mm256_castsi256_ps(sy), swap));
                const __m256i ty = _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(sy), _mm256_castsi256_ps(sx), swap));
                sx = _mm256_sign_epi32(tx, _mm256_or_si256(_mm256_xor_si256(v, v1), one));
                sy = _mm256_sign_epi32(ty, _mm256_or_si256(v, one));
            }
            // sin and cos nodes of the 8 intervals: one 16-byte entry per lane, transposed
            const __m256i y0 = two_rows(sc, ti[0], ti[4]), y1 = two_rows(sc, ti[1], ti[5]);
            const __m256i y2 = two_rows(sc, ti[2], ti[6]), y3 = two_rows(sc, ti[3], ti[7]);
            const __m256i t0 = _mm256_unpacklo_epi32(y0, y1), t1 = _mm256_unpacklo_epi32(y2, y3);
            const __m256i t2 = _mm256_unpackhi_epi32(y0, y1), t3 = _mm256_unpackhi_epi32(y2, y3);
            const __m256i s0 = _mm256_unpacklo_epi64(t0, t1), ds = _mm256_unpackhi_epi64(t0, t1);
            const __m256i c1 = _mm256_unpacklo_epi64(t2, t3), dc = _mm256_unpackhi_epi64(t2, t3);
            const __m256i s_q24 = _mm256_add_epi32(s0, _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(ds, f), half), 16));
            const __m256i c_q24 = _mm256_sub_epi32(c1, _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(dc, f), half), 16));
            // dr_chord_deficit_q25 (q2h * C2 / 2^16 is 0 below DR_OMK_C4_FROM, and the product 0 for q2h = 0: no branch)
            const __m256i q = _mm256_srli_epi32(_mm256_abs_epi32(d32), 11);  // |dtheta| < 2^27: 16 bits
            const __m256i q2h = _mm256_srli_epi32(_mm256_mullo_epi32(q, q), 16);
            const __m256i c = _mm256_sub_epi32(k32(53901u), _mm256_srli_epi32(_mm256_mullo_epi32(q2h, k32(26u)), 16));
            const __m256i omk = _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(q2h, c), half), 16);
            const __m256i oh = _mm256_add_epi32(_mm256_srli_epi32(omk, 1), k32(0x10000u));
            const __m256i ks = gain_q23(s_q24, omk, oh);
            const __m256i kc = gain_q23(c_q24, omk, oh);
            // dx = kc Sx - ks Sy, dy = ks Sx + kc Sy modulo 2^32: the core's three products give the same bits
            const __m256i ax = _mm256_sub_epi32(_mm256_mullo_epi32(kc, sx), _mm256_mullo_epi32(ks, sy));
            const __m256i ay = _mm256_add_epi32(_mm256_mullo_epi32(ks, sx), _mm256_mullo_epi32(kc, sy));
            const __m256i dx = _mm256_and_si256(shr_round8(ax), lanes);
            const __m256i dy = _mm256_and_si256(shr_round8(ay), lanes);
            cdx = _mm256_add_epi32(cdx, dx);
            cdy = _mm256_add_epi32(cdy, dy);
            cax = _mm256_add_epi32(cax, _mm256_abs_epi32(dx));
            cay = _mm256_add_epi32(cay, _mm256_abs_epi32(dy));
        }
        add_i32_as_i64(cdx, sdx);
        add_i32_as_i64(cdy, sdy);
        add_u32_as_u64(cax, adx);
        add_u32_as_u64(cay, ady);
    }
    alignas(32) std::int64_t a[4][4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a[0]), sdx);
    _mm256_store_si256(reinterpret_cast<__m256i*>(a[1]), sdy);
    _mm256_store_si256(reinterpret_cast<__m256i*>(a[2]), adx);
    _mm256_store_si256(reinterpret_cast<__m256i*>(a[3]), ady);
    for (int l = 0; l < 4; ++l) {
        out.dx_q16 += a[0][l];
        out.dy_q16 += a[1][l];
        out.abs_dx_q16 += static_cast<std::uint64_t>(a[2][l]);
        out.abs_dy_q16 += static_cast<std::uint64_t>(a[3][l]);
    }
    for (; i < r.n; ++i) {
        std::int64_t dx = 0, dy = 0;
        step_one(cfg, r, i, heading48 + s.dtheta48[i], dx, dy);
        add_displacement(out, dx, dy);
    }
    return out;
}

#endif  // DR_STEP_BLOCK_X86

}  // namespace

const DthetaTable& dtheta_table(const dr_config_t& cfg) {
    thread_local std::unique_ptr<DthetaTable> t;
    if (!t) t = std::make_unique<DthetaTable>();
    if (t->box_dy < 0 || !same_config(t->cfg, cfg)) build_dtheta_table(*t, cfg);
    return *t;
}

const SinCosTable& sin_cos_table() {
    static const SinCosTable t = [] {
        SinCosTable x{};
        for (unsigned i = 0; i < 512; ++i) {
            x.e[i][0] = dr_sin_q24[i];
            x.e[i][1] = static_cast<std::uint16_t>(dr_sin_q24[i + 1] - dr_sin_q24[i]);
            x.e[i][2] = dr_sin_q24[512 - i];
            x.e[i][3] = static_cast<std::uint16_t>(dr_sin_q24[512 - i] - dr_sin_q24[511 - i]);
        }
        return x;
    }();
    return t;
}

Isa best_isa() {
#if defined(DR_STEP_BLOCK_X86)
    if (__builtin_cpu_supports("avx2")) return Isa::kAvx2;
#endif
    return Isa::kScalar;
}

Headings heading_changes(const dr_config_t& cfg, const Rows& rows, const Scratch& s, Isa isa) {
#if defined(DR_STEP_BLOCK_X86)
    if (isa == Isa::kAvx2) return heading_changes_avx2(cfg, rows, s);
#else
    (void)isa;
#endif
    Headings h;
    heading_changes_scalar(cfg, rows, s, 0, 0, h);
    return h;
}

Displacements displacements(const dr_config_t& cfg, const Rows& rows, const Scratch& s, std::uint64_t heading48, Isa isa) {
#if defined(DR_STEP_BLOCK_X86)
    if (isa == Isa::kAvx2) return displacements_avx2(cfg, rows, s, heading48);
#else
    (void)isa;
#endif
    Displacements d;
    for (std::size_t i = 0; i < rows.n; ++i) {
        std::int64_t dx = 0, dy = 0;
        step_one(cfg, rows, i, heading48 + s.dtheta48[i], dx, dy);
        add_displacement(d, dx, dy);
    }
    return d;
}

}  // namespace drtool::stepblock
