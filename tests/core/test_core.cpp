// SPDX-License-Identifier: MIT
// Tests of the fixed-point core: each equation on its own, the motions of issue 2, and fidelity to the
// float64 oracle (tests/oracle) on the same integer counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "dead_reckoning.h"
#include "dr_values.hpp"
#include "dr_fixed.h"
#include "dr_tables.h"
#include "dr_oracle.hpp"
#include "trace_gen.hpp"
#include "units.hpp"

namespace {

using dr_test::CountSample;
using drtool::kPi;

constexpr double kBam32PerRad = 4294967296.0 / (2.0 * kPi);

dr_config_t config(std::uint16_t d) {
    dr_config_t c;
    EXPECT_EQ(dr_config_init(&c, d), DR_CONFIG_OK);
    return c;
}

double x_of(const dr_pose_t& p) { return drtool::pos_to_counts(p.x); }
double y_of(const dr_pose_t& p) { return drtool::pos_to_counts(p.y); }
double deg_of(const dr_pose_t& p) { return drtool::bam32_to_deg(p.heading_bam32); }
double wrap_diff_deg(double a, double b) { return drtool::wrap_deg(a - b); }

// Runs the core and the oracle side by side; returns the largest deviations.
struct Fidelity {
    double max_dx = 0, max_dy = 0, max_dtheta_deg = 0;
    dr_pose_t core{};
    dr_oracle::Pose ref{};
    unsigned saturated = 0;
};

Fidelity run_both(const std::vector<CountSample>& trace, std::uint16_t d) {
    Fidelity f;
    const dr_config_t cfg = config(d);
    dr_pose_reset(&f.core);
    for (const auto& s : trace) {
        if (dr_step(&cfg, &f.core, &s.left, &s.right, nullptr) != DR_STEP_OK) ++f.saturated;
        dr_oracle::step(f.ref, {double(s.left.dx_counts), double(s.left.dy_counts)},
                        {double(s.right.dx_counts), double(s.right.dy_counts)}, d);
        f.max_dx = std::max(f.max_dx, std::fabs(x_of(f.core) - f.ref.x));
        f.max_dy = std::max(f.max_dy, std::fabs(y_of(f.core) - f.ref.y));
        f.max_dtheta_deg =
            std::max(f.max_dtheta_deg, std::fabs(wrap_diff_deg(deg_of(f.core), f.ref.theta * 180.0 / kPi)));
    }
    return f;
}

std::vector<CountSample> repeat(CountSample s, std::size_t n) { return std::vector<CountSample>(n, s); }

// ---------------------------------------------------------------- integer helpers (dr_fixed)

__int128 to_i128(dr_u64_t v) {
    return static_cast<__int128>(static_cast<std::int64_t>((static_cast<std::uint64_t>(v.hi) << 32) | v.lo));
}
dr_u64_t from_i64(std::int64_t x) {
    const auto u = static_cast<std::uint64_t>(x);
    return {static_cast<std::uint32_t>(u >> 32), static_cast<std::uint32_t>(u & 0xFFFFFFFFu)};
}
// Exact round-half-even of x / 2^s.
std::int64_t ref_round_half_even(__int128 x, int s) {
    __int128 d = static_cast<__int128>(1) << s;
    __int128 q = x >= 0 ? x / d : -((-x + d - 1) / d);  // floor
    __int128 r = x - q * d;
    if (2 * r > d || (2 * r == d && (q & 1) != 0)) ++q;
    return static_cast<std::int64_t>(q);
}

TEST(FixedHelpers, ProductsAreExact) {
    std::mt19937_64 rng(7);
    for (int i = 0; i < 200000; ++i) {
        const auto a = static_cast<std::uint32_t>(rng());
        const auto b = static_cast<std::uint32_t>(rng() >> (rng() % 32));
        dr_u64_t p = dr_value_mul_u32_u32(a, b);
        ASSERT_EQ((static_cast<std::uint64_t>(p.hi) << 32) | p.lo, static_cast<std::uint64_t>(a) * b);
        const auto sa = static_cast<std::int32_t>(rng());
        const auto sb = static_cast<std::int32_t>(rng() >> (rng() % 32));
        ASSERT_EQ(to_i128(dr_value_mul_s32_s32(sa, sb)), static_cast<__int128>(sa) * sb);
        ASSERT_EQ(to_i128(dr_value_mul_s32_u32(sa, b)), static_cast<__int128>(sa) * b);
    }
    EXPECT_EQ(to_i128(dr_value_mul_s32_s32(INT32_MIN, INT32_MIN)), static_cast<__int128>(INT32_MIN) * INT32_MIN);
    EXPECT_EQ(dr_u32_abs(INT32_MIN), 0x80000000u);
}

TEST(FixedHelpers, RoundingShiftsAreNearestTiesToEven) {
    std::mt19937_64 rng(11);
    for (int i = 0; i < 200000; ++i) {
        const auto x = static_cast<std::int64_t>(rng()) >> (rng() % 40);
        const int s = 1 + static_cast<int>(rng() % 40);
        const std::int64_t want = ref_round_half_even(x, s);
        std::uint8_t ovf = 0;
        const std::int32_t got = dr_value_s64_shr_round(from_i64(x), static_cast<std::uint8_t>(s), &ovf);
        if (want > INT32_MAX || want < -static_cast<std::int64_t>(INT32_MAX)) {
            ASSERT_EQ(ovf, 1u) << x << " >> " << s;
        } else {
            ASSERT_EQ(ovf, 0u) << x << " >> " << s;
            ASSERT_EQ(got, want) << x << " >> " << s;
        }
        const auto x32 = static_cast<std::int32_t>(rng());
        const int s32 = static_cast<int>(rng() % 31);
        ASSERT_EQ(dr_s32_shr_round(x32, static_cast<std::uint8_t>(s32)), ref_round_half_even(x32, s32));
        ASSERT_EQ(dr_s32_asr(x32, static_cast<std::uint8_t>(s32)),
                  static_cast<std::int32_t>(std::floor(static_cast<double>(x32) / std::ldexp(1.0, s32))));
    }
    // Ties go to even, symmetrically for both signs: no drift one way.
    std::uint8_t ovf = 0;
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(5), 1, &ovf), 2);  // 2.5 -> 2
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(7), 1, &ovf), 4);  // 3.5 -> 4
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(-5), 1, &ovf), -2);
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(-7), 1, &ovf), -4);
    EXPECT_EQ(ovf, 0u);
}

// The product-then-round the calibration and the slip detector call per sample, against the exact product.
TEST(FixedHelpers, ProductShiftedIsTheExactRoundingOrAnOverflow) {
    std::mt19937_64 rng(33);
    for (int i = 0; i < 300000; ++i) {
        const auto a = static_cast<std::int32_t>(rng()) >> (rng() % 32);
        const auto b = (i % 97 == 0) ? INT32_MIN : static_cast<std::int32_t>(rng()) >> (rng() % 32);
        const auto shift = static_cast<std::uint8_t>(1 + rng() % 62);
        const std::int64_t want = ref_round_half_even(static_cast<__int128>(a) * b, shift);
        std::uint8_t ovf = 0;
        const std::int32_t got = dr_mul_s32_s32_shr_round(a, b, shift, &ovf);
        if (want > INT32_MAX || want < -static_cast<std::int64_t>(INT32_MAX)) {
            ASSERT_EQ(ovf, 1u) << a << " * " << b << " >> " << int(shift);
            ASSERT_EQ(got, 0);
        } else {
            ASSERT_EQ(ovf, 0u) << a << " * " << b << " >> " << int(shift);
            ASSERT_EQ(got, want) << a << " * " << b << " >> " << int(shift);
        }
    }
    std::uint8_t ovf = 0;
    EXPECT_EQ(dr_mul_s32_s32_shr_round(3, 1, 1, &ovf), 2);    // 1.5 -> 2
    EXPECT_EQ(dr_mul_s32_s32_shr_round(5, -1, 1, &ovf), -2);  // -2.5 -> -2
    EXPECT_EQ(dr_mul_s32_s32_shr_round(INT32_MIN, INT32_MIN, 62, &ovf), 1);
    EXPECT_EQ(ovf, 0u);
    EXPECT_EQ(dr_mul_s32_s32_shr_round(INT32_MIN, INT32_MIN, 31, &ovf), 0);  // 2^31: refused
    EXPECT_EQ(ovf, 1u);
}

// The signed 32 x 32 product and the 64-bit sum and difference (dr_fixed.h), against 128-bit arithmetic: random
// operands of every magnitude, the extremes, and sums whose low words carry or borrow.
TEST(FixedHelpers, SignedProductSumAndDifferenceAreExactModulo2To64) {
    const auto to_u64 = [](const dr_u64_t& v) { return (static_cast<std::uint64_t>(v.hi) << 32) | v.lo; };
    const auto from_u64 = [](std::uint64_t x) {
        return dr_u64_t{static_cast<std::uint32_t>(x >> 32), static_cast<std::uint32_t>(x)};
    };
    std::mt19937_64 rng(34);
    const std::int32_t extremes[] = {0, 1, -1, INT32_MAX, INT32_MIN, INT32_MIN + 1};
    for (int i = 0; i < 200000; ++i) {
        const auto a = (i < 36) ? extremes[i / 6] : static_cast<std::int32_t>(rng()) >> (rng() % 32);
        const auto b = (i < 36) ? extremes[i % 6] : static_cast<std::int32_t>(rng()) >> (rng() % 32);
        dr_u64_t p{};
        dr_mul_s32_s32(a, b, &p);
        ASSERT_EQ(static_cast<std::int64_t>(to_u64(p)), static_cast<std::int64_t>(a) * b) << a << " * " << b;
        // Low words near 2^32 half the time, so that the carry and the borrow are both taken and not.
        const std::uint64_t x = (i % 2) ? rng() | 0xFFFFFF00u : rng();
        const std::uint64_t y = rng();
        const dr_u64_t dx = from_u64(x);
        const dr_u64_t dy = from_u64(y);
        dr_u64_t r{};
        dr_u64_add(&dx, &dy, &r);
        ASSERT_EQ(to_u64(r), x + y) << x << " + " << y;
        dr_u64_sub(&dx, &dy, &r);
        ASSERT_EQ(to_u64(r), x - y) << x << " - " << y;
    }
    // An output may be an input (dr_fixed.h): in place.
    dr_u64_t v = from_u64(0x00000001FFFFFFFFull);
    const dr_u64_t one = from_u64(1);
    dr_u64_add(&v, &one, &v);
    EXPECT_EQ(to_u64(v), 0x0000000200000000ull);
    dr_u64_sub(&v, &one, &v);
    EXPECT_EQ(to_u64(v), 0x00000001FFFFFFFFull);
}

// The general step's two wide roundings, against the exact products: random operands over their whole ranges, with
// the extremes, the small values (ties) and equal operands (the chord gain's phi^2) often.
TEST(FixedHelpers, Q30ProductAndTheDotProductAreExactRoundingsTiesToEven) {
    std::mt19937_64 rng(21);
    const auto pick = [&rng](std::int64_t lim) -> std::int64_t {
        switch (rng() % 6) {
            case 0: return lim;
            case 1: return -lim;
            case 2: return static_cast<std::int64_t>(rng() % 256) - 128;
            default: return static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(2 * lim + 1)) - lim;
        }
    };
    for (int i = 0; i < 300000; ++i) {
        const auto a = static_cast<std::uint32_t>(rng() & 0x7FFFFFFFu) >> (rng() % 4 == 0 ? rng() % 31 : 0);
        const auto b = (rng() % 4 == 0) ? a : static_cast<std::uint32_t>(rng() & 0x7FFFFFFFu);
        ASSERT_EQ(dr_mul_u31_u31_shr30_round(a, b), ref_round_half_even(static_cast<__int128>(a) * b, 30))
            << a << " " << b;
        const std::int64_t p = pick(1 << 30), x = pick(1 << 16), q = pick(1 << 30), y = pick(1 << 16);
        const __int128 sum = static_cast<__int128>(p) * x + static_cast<__int128>(q) * y;
        if (sum >= (static_cast<__int128>(1) << 47) || sum <= -(static_cast<__int128>(1) << 47)) {
            continue;  // outside the contract (|a x + b y| < 2^47)
        }
        ASSERT_EQ(dr_dot2_shr17_round(static_cast<std::int32_t>(p), static_cast<std::int32_t>(x),
                                      static_cast<std::int32_t>(q), static_cast<std::int32_t>(y)),
                  ref_round_half_even(sum, 17))
            << p << "*" << x << " + " << q << "*" << y;
    }
    EXPECT_EQ(dr_mul_u31_u31_shr30_round(0x7FFFFFFFu, 0x7FFFFFFFu), 0xFFFFFFFCu);
    EXPECT_EQ(dr_mul_u31_u31_shr30_round(0x20000000u, 1u), 0u);                            // 1/2 -> 0
    EXPECT_EQ(dr_mul_u31_u31_shr30_round(0x60000000u, 1u), 2u);                            // 3/2 -> 2
    EXPECT_EQ(dr_dot2_shr17_round(0x10000, 1, 0, 0), 0);                                   // 1/2 -> 0
    EXPECT_EQ(dr_dot2_shr17_round(-0x30000, 1, 0, 0), -2);                                 // -3/2 -> -2
    EXPECT_EQ(dr_dot2_shr17_round(1 << 30, -65536, -((1 << 30) - 1), 65536), -(1 << 30));  // -2^30 + 1/2
}

// ---------------------------------------------------------------- configuration

TEST(Config, RotationConstantIsTwoToThe32OverTwoPiD) {
    for (unsigned d : {16u, 17u, 100u, 400u, 1600u, 1601u, 12345u, 65535u}) {
        dr_config_t c = config(static_cast<std::uint16_t>(d));
        const double got = std::ldexp(static_cast<double>(c.rot_mant), -static_cast<int>(c.rot_shift));
        const double want = 4294967296.0 / (2.0 * kPi * d);
        EXPECT_NEAR(got / want, 1.0, 1e-9) << "D=" << d;
        EXPECT_GE(c.rot_mant, 0x80000000u);
    }
    dr_config_t c;
    EXPECT_EQ(dr_config_init(&c, 15), DR_CONFIG_E_BASELINE_RANGE);
    EXPECT_EQ(dr_config_init(&c, 0), DR_CONFIG_E_BASELINE_RANGE);
}

// x / 2^shift rounded to nearest, ties to even (exact, 64-bit unsigned x).
std::uint64_t shr_round_even(std::uint64_t x, unsigned shift) {
    if (shift == 0) return x;
    const std::uint64_t q = x >> shift;
    const std::uint64_t rem = x & ((std::uint64_t{1} << shift) - 1);
    const std::uint64_t half = std::uint64_t{1} << (shift - 1);
    return (rem > half || (rem == half && (q & 1) != 0)) ? q + 1 : q;
}

// Every baseline's constants are the exact roundings of their definition (dr_config_init computes them digit by digit,
// dr_config.c): quot = round(C / D) with C = round(2^62 / (2 pi)), then its first rounding that fits 32 bits, and its
// rounding to Q48.
TEST(Config, ConstantsAreTheExactRoundingsForEveryBaseline) {
    const std::uint64_t c62 = 733972625820500307ull;  // round(2^62 / (2 pi))
    unsigned wrong = 0;
    for (unsigned d = DR_BASELINE_MIN_COUNTS; d <= 0xFFFFu; ++d) {
        dr_config_t c;
        ASSERT_EQ(dr_config_init(&c, static_cast<std::uint16_t>(d)), DR_CONFIG_OK);
        std::uint64_t quot = c62 / d;
        if (2 * (c62 % d) >= d) ++quot;  // the division's rounding: to nearest, a half up
        unsigned r = 0;
        while (shr_round_even(quot, r) > 0xFFFFFFFFull) ++r;
        const std::uint64_t mant = shr_round_even(quot, r);
        const std::uint64_t k48 = shr_round_even(quot, 14);
        const bool same = c.rot_mant == mant && c.rot_shift == 30 - r && c.rot48[0] == (k48 & 0xFFFFu) &&
                          c.rot48[1] == ((k48 >> 16) & 0xFFFFu) && c.rot48[2] == ((k48 >> 32) & 0xFFFFu) &&
                          (k48 >> 48) == 0 && c.baseline_counts == d;
        if (!same && ++wrong <= 5)
            ADD_FAILURE() << "D=" << d << ": rot_mant " << c.rot_mant << " (want " << mant << ")";
    }
    EXPECT_EQ(wrong, 0u);
}

// ---------------------------------------------------------------- Eqs. 3-6 (rotation)

TEST(Eq3to6, RotationMatchesLawOfCosinesOfTheOracle) {
    const std::uint16_t d = 1600;
    const dr_config_t cfg = config(d);
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> u(-4000, 4000);
    for (int i = 0; i < 100000; ++i) {
        const int xl = u(rng) / (1 + i % 50), yl = u(rng) / (1 + i % 7), xr = xl + (i % 3 == 0 ? u(rng) % 5 : 0),
                  yr = u(rng) / (1 + i % 5);
        std::uint8_t sat = 0;
        const std::int32_t got = dr_eq6_dtheta_bam32(&cfg, xr - xl, yr - yl, &sat);
        const dr_oracle::Reading l{double(xl), double(yl)}, r{double(xr), double(yr)};
        const double want =
            dr_oracle::eq5_eq6_dtheta_rad(dr_oracle::eq3_eq4_arc(l), dr_oracle::eq3_eq4_arc(r), l, r, d);
        if (std::fabs(want) >= kPi) {
            ASSERT_EQ(sat, 1u);
            continue;
        }
        ASSERT_EQ(sat, 0u);
        // sqrt table: relative 5e-7; the constant: 1e-9; rounding: 0.5 LSB.
        ASSERT_NEAR(got, want * kBam32PerRad, std::fabs(want * kBam32PerRad) * 6e-7 + 1.0)
            << "l=(" << xl << "," << yl << ") r=(" << xr << "," << yr << ")";
    }
}

TEST(Eq3to6, EqualForwardReadingsGiveNoRotationAndReportTheResidual) {
    const dr_config_t cfg = config(1600);
    dr_pose_t p;
    dr_pose_reset(&p);
    const dr_mouse_counts_t l{-3, 50}, r{4, 50};
    dr_step_report_t rep;
    EXPECT_EQ(dr_step(&cfg, &p, &l, &r, &rep), DR_STEP_OK);
    EXPECT_EQ(rep.dtheta_bam32, 0);
    EXPECT_EQ(rep.residual_x_counts, 7);
    EXPECT_EQ(p.heading_bam32, 0u);
    EXPECT_DOUBLE_EQ(x_of(p), 0.5);  // mean reading (0.5, 50)
    EXPECT_DOUBLE_EQ(y_of(p), 50.0);
}

// dr_step's fast step has its own copy of Eq. 6's square-root branch (16-bit inputs); it must give the same bits
// as dr_eq6_dtheta_bam32 for every reading difference it takes, and the general path the same beyond.
TEST(Eq3to6, FastStepRotationIsBitIdenticalToEq6ForEveryDifference) {
    for (const std::uint16_t d : {std::uint16_t{16}, std::uint16_t{400}, std::uint16_t{1600}, std::uint16_t{65535}}) {
        const dr_config_t cfg = config(d);
        for (int dx = -511; dx <= 511; dx += (d == 1600 ? 1 : 7)) {
            for (int dy = -511; dy <= 511; ++dy) {
                // Readings within the fast range (-255..256) whose differences are (dx, dy).
                const dr_mouse_counts_t l{static_cast<std::int16_t>(-(dx / 2)), static_cast<std::int16_t>(-(dy / 2))};
                const dr_mouse_counts_t r{static_cast<std::int16_t>(l.dx_counts + dx),
                                          static_cast<std::int16_t>(l.dy_counts + dy)};
                dr_pose_t p;
                dr_pose_reset(&p);
                dr_step_report_t rep;
                dr_step(&cfg, &p, &l, &r, &rep);
                std::uint8_t sat = 0;
                ASSERT_EQ(rep.dtheta_bam32, dr_eq6_dtheta_bam32(&cfg, dx, dy, &sat))
                    << "D=" << d << " dx=" << dx << " dy=" << dy;
            }
        }
    }
}

// Readings just inside and just outside the fast step's range (-255..256, |S_x| + |S_y| <= 255, |dtheta| < pi/16)
// move the pose like the oracle on both sides of each bound.
TEST(Motion, FastAndGeneralPathsAgreeAcrossTheirBoundaries) {
    const std::uint16_t d = 1600;
    const std::vector<CountSample> cases = {
        {{0, 128}, {0, 127}},      // fast (|S| = 255)
        {{0, 128}, {0, 128}},      // general: |S| = 256
        {{0, -128}, {0, -127}},    // fast
        {{0, -128}, {0, -128}},    // general
        {{-50, 100}, {-50, 2}},    // fast: |S_x| + |S_y| = 100 + 102 = 202; turning
        {{-60, 100}, {-60, 100}},  // general: 120 + 200 = 320
        {{0, 256}, {0, -255}},     // general: spin, readings at the limits of the fast range
        {{0, 257}, {0, -257}},     // general: readings outside it
        {{0, -150}, {0, 163}},     // dtheta = 313 / 1600 rad = just under pi/16: fast
        {{0, -150}, {0, 165}},     // just over: general
        {{-1, -150}, {2, 164}},    // square-root branch at the bound
    };
    for (const auto& c : cases) {
        Fidelity f = run_both(repeat(c, 400), d);
        EXPECT_LT(f.max_dx, 0.01) << c.left.dx_counts << "," << c.left.dy_counts << " " << c.right.dx_counts << ","
                                  << c.right.dy_counts;
        EXPECT_LT(f.max_dy, 0.01) << c.left.dx_counts << "," << c.left.dy_counts << " " << c.right.dx_counts << ","
                                  << c.right.dy_counts;
        EXPECT_LT(f.max_dtheta_deg, 1e-5);  // after 400 steps of up to 0.2 rad: 80 rad, relative 2e-9
    }
}

TEST(Eq3to6, RotationSaturatesAtHalfATurnAndSaysSo) {
    const dr_config_t cfg = config(16);  // pi * D = 50.3 counts
    std::uint8_t sat = 0;
    EXPECT_EQ(dr_eq6_dtheta_bam32(&cfg, 0, 50, &sat), static_cast<std::int32_t>(std::lround(50.0 / 16 * kBam32PerRad)));
    EXPECT_EQ(sat, 0u);
    EXPECT_EQ(dr_eq6_dtheta_bam32(&cfg, 0, 51, &sat), INT32_MAX);
    EXPECT_EQ(sat, 1u);
    sat = 0;
    EXPECT_EQ(dr_eq6_dtheta_bam32(&cfg, 3, -65535, &sat), -INT32_MAX);
    EXPECT_EQ(sat, 1u);
    dr_pose_t p;
    dr_pose_reset(&p);
    const dr_mouse_counts_t l{0, -32768}, r{0, 32767};
    dr_step_report_t rep;
    EXPECT_EQ(dr_step(&cfg, &p, &l, &r, &rep), DR_STEP_ROTATION_SATURATED);
    EXPECT_EQ(rep.status, DR_STEP_ROTATION_SATURATED);
}

// Eq. 6 saturates at |dtheta| >= pi exactly (the header's contract), also when the magnitude is only just past half a
// turn (in [2^47, 2^47 + 2^32) units of 2^-48 turn its high word is exactly 0x8000). D = 20000: pi D = 62831.85, so a
// difference of 62832 counts is 3.14160 rad (saturated) and 62831 is 3.14155 rad (not).
TEST(Eq3to6, RotationJustPastHalfATurnSaturatesAndJustUnderDoesNot) {
    const dr_config_t cfg = config(20000);
    std::uint8_t sat = 0;
    const dr_u64_t over = dr_value_eq6_dtheta_bam48(&cfg, 0, 62832, &sat);
    EXPECT_EQ(sat, 1u);
    EXPECT_EQ((static_cast<std::uint64_t>(over.hi) << 32) | over.lo, (std::uint64_t{1} << 47) - 65536u);  // just under
    sat = 0;
    EXPECT_EQ(dr_eq6_dtheta_bam32(&cfg, 0, -62832, &sat), -INT32_MAX);
    EXPECT_EQ(sat, 1u);
    sat = 0;
    const dr_u64_t under = dr_value_eq6_dtheta_bam48(&cfg, 0, 62831, &sat);
    EXPECT_EQ(sat, 0u);
    // 62831 * round(2^48 / (2 pi D)): within half a unit per count of the exact value.
    const double exact = 62831.0 / (2.0 * kPi * 20000.0) * 281474976710656.0;
    EXPECT_NEAR(static_cast<double>((static_cast<std::uint64_t>(under.hi) << 32) | under.lo), exact, 0.5 * 62831 + 1);
    dr_pose_t p;
    dr_pose_reset(&p);
    const dr_mouse_counts_t l{0, -31416}, r{0, 31416}, r1{0, 31415};
    EXPECT_EQ(dr_step(&cfg, &p, &l, &r, nullptr), DR_STEP_ROTATION_SATURATED);
    EXPECT_EQ(dr_step(&cfg, &p, &l, &r1, nullptr), DR_STEP_OK);
}

// ---------------------------------------------------------------- trig and chord gain (Eqs. 10-18)

TEST(Trig, SinCosWithinInterpolationBound) {
    std::mt19937_64 rng(5);
    double worst = 0, sum_len = 0;
    const int n = 300000;
    for (int i = 0; i < n; ++i) {
        const auto a = static_cast<std::uint32_t>(rng());
        std::int32_t s, c;
        dr_sin_cos_q30(a, &s, &c);
        const double rad = a / kBam32PerRad;
        worst =
            std::max({worst, std::fabs(s / 1073741824.0 - std::sin(rad)), std::fabs(c / 1073741824.0 - std::cos(rad))});
        sum_len += std::hypot(s / 1073741824.0, c / 1073741824.0) - 1.0;
    }
    // Nodes raised by (pi/1024)^2 / 12: |error| <= 7.9e-7, plus the Q24 nodes' rounding (3e-8).
    EXPECT_LT(worst, 8.3e-7);
    // ... and the length of (cos, sin), which scales every step's displacement, is right on average (a
    // one-sided table would be 7.9e-7 short on average and shorten every straight drive by that much).
    EXPECT_LT(std::fabs(sum_len / n), 3e-8);
    for (std::uint32_t q = 0; q < 4; ++q) {
        std::int32_t s, c;
        dr_sin_cos_q30(q << 30, &s, &c);
        const std::int32_t one = 1 << 30;
        const std::int32_t ws[4] = {0, one, 0, -one}, wc[4] = {one, 0, -one, 0};
        EXPECT_EQ(s, ws[q]);
        EXPECT_EQ(c, wc[q]);
    }
}

TEST(Trig, SineTableStepsFitTheFastStepsSixteenBitProducts) {
    // dead_reckoning.c interpolates dr_sin_q24 with the difference of two consecutive nodes as a uint16_t (one
    // 16 x 16 product each): every difference must be in [0, 2^16). The last node is sin(pi/2) = 1.0 in Q24.
    for (unsigned i = 0; i + 1 < DR_SIN_TABLE_SIZE; ++i) {
        ASSERT_LE(dr_sin_q24[i], dr_sin_q24[i + 1]) << "entry " << i;
        ASSERT_LT(dr_sin_q24[i + 1] - dr_sin_q24[i], 1u << 16) << "entry " << i;
    }
    EXPECT_EQ(dr_sin_q24[DR_SIN_TABLE_SIZE - 1], 1u << 24);
}

TEST(ChordGain, IsSinHalfOverHalfAndOneAtZero) {
    EXPECT_EQ(dr_chord_gain_q30(0), 1u << 30);
    double worst = 0;
    for (std::int64_t v64 = 1; v64 <= INT32_MAX; v64 += 1 + v64 / 200) {
        const auto v = static_cast<std::int32_t>(v64);
        const double phi = v / kBam32PerRad;
        const double want = std::sin(phi / 2) / (phi / 2);
        worst = std::max(worst, std::fabs(dr_chord_gain_q30(v) / 1073741824.0 - want));
        ASSERT_EQ(dr_chord_gain_q30(v), dr_chord_gain_q30(-v));
    }
    EXPECT_LT(worst, 3e-7);
    EXPECT_NEAR(dr_chord_gain_q30(INT32_MAX) / 1073741824.0, 2.0 / kPi, 1e-6);
}

TEST(Eq7to15, EndPointsOnTheArcsEqualTheChordForm) {
    // One step from the start pose: the oracle's Eqs. 7-15 against the core's k R(dtheta/2) m.
    const std::uint16_t d = 1600;
    const dr_config_t cfg = config(d);
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> u(-255, 255);
    for (int i = 0; i < 20000; ++i) {
        const int xl = u(rng) / 8, yl = u(rng), yr = u(rng);
        const dr_mouse_counts_t l{static_cast<std::int16_t>(xl), static_cast<std::int16_t>(yl)};
        const dr_mouse_counts_t r{static_cast<std::int16_t>(xl), static_cast<std::int16_t>(yr)};
        dr_pose_t p;
        dr_pose_reset(&p);
        dr_step_report_t rep;
        dr_step(&cfg, &p, &l, &r, &rep);
        dr_oracle::Pose o;
        dr_oracle::StepDetail sd = dr_oracle::step(o, {double(xl), double(yl)}, {double(xl), double(yr)}, d);
        // sin/cos interpolation (magnitude <= 1.2e-6 relative) plus the Q14 rounding of the step.
        const double tol = 1.25e-6 * std::hypot(sd.dx_robot, sd.dy_robot) + 1.0 / 16384;  // + 1 LSB of the Q14 report
        ASSERT_NEAR(rep.dx_world_q14 / 16384.0, sd.dx_robot, tol) << i;
        ASSERT_NEAR(rep.dy_world_q14 / 16384.0, sd.dy_robot, tol) << i;
    }
}

// ---------------------------------------------------------------- motions

TEST(Motion, ZeroReadingsOnBothMiceLeaveThePose) {
    const dr_config_t cfg = config(1600);
    dr_pose_t p;
    dr_pose_reset(&p);
    const dr_mouse_counts_t z{0, 0};
    for (int i = 0; i < 1000; ++i) EXPECT_EQ(dr_step(&cfg, &p, &z, &z, nullptr), DR_STEP_OK);
    EXPECT_EQ(p.x.counts, 0);
    EXPECT_EQ(p.x.frac_q16, 0u);
    EXPECT_EQ(p.y.counts, 0);
    EXPECT_EQ(p.y.frac_q16, 0u);
    EXPECT_EQ(p.heading_bam32, 0u);
}

TEST(Motion, ZeroReadingOnOneMousePivotsAboutIt) {
    // Left still, right forward 16 counts a step: the robot pivots about the left mouse; after n steps the
    // centre is on the circle of radius D/2 about (-D/2, 0).
    for (int sign : {+1, -1}) {
        const double d = 1600;
        const auto tr = repeat({{0, 0}, {0, static_cast<std::int16_t>(16 * sign)}}, 300);
        Fidelity f = run_both(tr, 1600);
        const double th = sign * 300 * 16.0 / d;
        EXPECT_NEAR(x_of(f.core), -d / 2 + d / 2 * std::cos(th), 0.01);
        EXPECT_NEAR(y_of(f.core), d / 2 * std::sin(th), 0.01);
        EXPECT_LT(f.max_dx, 0.01);
        EXPECT_LT(f.max_dy, 0.01);
        EXPECT_LT(f.max_dtheta_deg, 1e-4);
    }
    const auto tr = repeat({{0, 16}, {0, 0}}, 300);  // the other mouse still
    Fidelity f = run_both(tr, 1600);
    EXPECT_NEAR(x_of(f.core), 800 - 800 * std::cos(-3.0), 0.01);
    EXPECT_NEAR(y_of(f.core), -800 * std::sin(-3.0), 0.01);
}

TEST(Motion, TranslationsAreExact) {
    struct Case {
        dr_mouse_counts_t m;
        double x, y;
    };
    const Case cases[] = {{{0, 10}, 0, 1000},    // forward (the conventions check)
                          {{0, -10}, 0, -1000},  // backward
                          {{10, 0}, 1000, 0},    // sideways right ("crawling")
                          {{-10, 0}, -1000, 0},  // sideways left
                          {{7, 7}, 700, 700},    // diagonal
                          {{-255, 255}, -25500, 25500}, {{3, -8}, 300, -800}};
    const dr_config_t cfg = config(1600);
    for (const auto& c : cases) {
        dr_pose_t p;
        dr_pose_reset(&p);
        for (int i = 0; i < 100; ++i) EXPECT_EQ(dr_step(&cfg, &p, &c.m, &c.m, nullptr), DR_STEP_OK);
        EXPECT_EQ(x_of(p), c.x);
        EXPECT_EQ(y_of(p), c.y);
        EXPECT_EQ(p.heading_bam32, 0u);
    }
}

TEST(Motion, SpinInPlaceBothWays) {
    // The conventions check: D = 1600, 157 x left (0,-16), right (0,+16): +0.02 rad each, ~+180 deg.
    for (int sign : {+1, -1}) {
        const auto s16 = static_cast<std::int16_t>(16 * sign);
        Fidelity f = run_both(repeat({{0, static_cast<std::int16_t>(-s16)}, {0, s16}}, 157), 1600);
        EXPECT_NEAR(deg_of(f.core), sign * 157 * 0.02 * 180 / kPi, 1e-5);
        EXPECT_EQ(x_of(f.core), 0.0);
        EXPECT_EQ(y_of(f.core), 0.0);
    }
}

TEST(Motion, ArcsOfManyCurvaturesBothWays) {
    // Constant readings = a constant twist: the centre runs on a circle of radius v / w (exact geometry).
    const double d = 1600;
    for (int v : {0, 1, 5, 40, 120, 250}) {
        for (int dy : {-400, -100, -17, -1, 1, 3, 17, 100, 400}) {
            const int yl = v - dy / 2, yr = v + (dy - dy / 2);
            if (std::abs(yl) > 255 || std::abs(yr) > 255) continue;
            const std::size_t n = 2000;
            Fidelity f =
                run_both(repeat({{0, static_cast<std::int16_t>(yl)}, {0, static_cast<std::int16_t>(yr)}}, n), 1600);
            const double w = (yr - yl) / d, vv = (yl + yr) / 2.0, th = w * n;
            const double x = -vv / w * (1 - std::cos(th)), y = vv / w * std::sin(th);
            const double tol = 1.5e-6 * std::fabs(vv) * n + 0.01;  // trig magnitude error grows with path length
            EXPECT_NEAR(x_of(f.core), x, tol) << "v=" << v << " dy=" << dy;
            EXPECT_NEAR(y_of(f.core), y, tol) << "v=" << v << " dy=" << dy;
            EXPECT_NEAR(wrap_diff_deg(deg_of(f.core), th * 180 / kPi), 0.0, 1e-4) << "v=" << v << " dy=" << dy;
        }
    }
}

TEST(Motion, TinyRotationsAccumulateLikeTheOracle) {
    // D = 65535 and a 1-count difference: 1.5e-5 rad per step.
    std::vector<CountSample> tr = repeat({{0, 100}, {0, 101}}, 20000);
    Fidelity f = run_both(tr, 65535);
    EXPECT_LT(f.max_dtheta_deg, 1e-5);
    // Bound: the sin/cos tables' magnitude error (<= 1.25e-6) times the path length (20000 * 100.5).
    EXPECT_LT(f.max_dx, 1.25e-6 * 20000 * 100.5 + 0.01);
    EXPECT_LT(f.max_dy, 1.25e-6 * 20000 * 100.5 + 0.01);
    EXPECT_NEAR(deg_of(f.core), 20000.0 / 65535 * 180 / kPi, 1e-5);
}

TEST(Motion, ExtremeReadings) {
    // +-255 (the PS/2 9-bit range) and the int16 limits, against the oracle, one step each from several
    // headings, and with no saturation unless the rotation reaches pi.
    const std::int16_t vals[] = {-32768, -32767, -255, -1, 0, 1, 255, 32767};
    const dr_config_t cfg = config(65535);
    for (auto a : vals)
        for (auto b : vals)
            for (auto c : vals) {
                const dr_mouse_counts_t l{a, b}, r{c, b};
                for (std::uint32_t h : {0u, 0x20000000u, 0x9876543Fu}) {
                    dr_pose_t p;
                    dr_pose_reset(&p);
                    p.heading_bam32 = h;
                    dr_step_report_t rep;
                    ASSERT_EQ(dr_step(&cfg, &p, &l, &r, &rep), DR_STEP_OK);
                    dr_oracle::Pose o;
                    o.theta = h / kBam32PerRad;
                    dr_oracle::step(o, {double(a), double(b)}, {double(c), double(b)}, 65535);
                    const double tol = 1e-3 + 1.25e-6 * std::hypot(double(a) + c, 2.0 * b) / 2;
                    ASSERT_NEAR(x_of(p), o.x, tol);
                    ASSERT_NEAR(y_of(p), o.y, tol);
                }
            }
    // The largest rotation that is not saturated, and one that is.
    const dr_config_t small = config(30000);  // hypot(65535, 50000) / 30000 = 2.75 rad
    dr_pose_t p;
    dr_pose_reset(&p);
    const dr_mouse_counts_t l{-32768, -25000}, r{32767, 25000};
    dr_step_report_t rep;
    EXPECT_EQ(dr_step(&small, &p, &l, &r, &rep), DR_STEP_OK);
    dr_oracle::Pose o;
    dr_oracle::step(o, {-32768, -25000}, {32767, 25000}, 30000);
    EXPECT_NEAR(rep.dtheta_bam32 / kBam32PerRad, o.theta, 1e-6);
    EXPECT_NEAR(x_of(p), o.x, 1e-2);
    EXPECT_NEAR(y_of(p), o.y, 1e-2);
}

TEST(Motion, PoseSaturatesAtTheInt32LimitAndSaysSo) {
    const dr_config_t cfg = config(1600);
    dr_pose_t p;
    dr_pose_reset(&p);
    p.y.counts = INT32_MAX - 100;
    const dr_mouse_counts_t f{0, 255};
    dr_step_report_t rep;
    EXPECT_EQ(dr_step(&cfg, &p, &f, &f, &rep), DR_STEP_POSE_SATURATED);
    EXPECT_EQ(p.y.counts, INT32_MAX);
    std::uint8_t ovf = 0;
    dr_value_pos_to_q8(p.y, &ovf);
    EXPECT_EQ(ovf, 1u);
    dr_pos_t q{(1 << 22) + 5, 0x8000u};
    ovf = 0;
    EXPECT_EQ(dr_value_pos_to_q8(q, &ovf), ((1 << 22) + 5) * 256 + 128);
    EXPECT_EQ(ovf, 0u);
    EXPECT_EQ(dr_value_pos_to_counts(q), (1 << 22) + 6);  // .5 -> even
    dr_pos_t r{-(1 << 22), 0x8000u};
    EXPECT_EQ(dr_value_pos_to_counts(r), -(1 << 22));  // -4194303.5 -> even
}

// The conversions' last-unit edges: a position whose rounding to Q8 carries past INT32_MAX overflows (flagged, 0),
// one just under does not; the largest Q8 at the negative end is exact. (Coverage: never reached before.)
TEST(Motion, PositionToQ8OverflowsOnlyWhereTheRoundingCarriesPastInt32) {
    struct Case {
        dr_pos_t pos;
        std::int32_t want;
        std::uint8_t ovf;
    };
    const Case cases[] = {
        {{0x7FFFFF, 0xFF7Fu}, INT32_MAX, 0},      // .99803 counts: Q8 0x7FFFFFFF, remainder below the half
        {{0x7FFFFF, 0xFF80u}, 0, 1},              // a tie, and INT32_MAX is odd: rounds up, past it
        {{0x7FFFFF, 0xFFFFu}, 0, 1},              // above the half: past it
        {{0x7FFFFF, 0xFE80u}, INT32_MAX - 1, 0},  // a tie below an even value stays
        {{-0x800000, 0x0000u}, INT32_MIN, 0},     // the negative end, exact
        {{-0x800000, 0x0080u}, INT32_MIN, 0},     // a tie above INT32_MIN (even): stays
        {{0x800000, 0x0000u}, 0, 1},              // 2^23 counts: out of range
        {{-0x800001, 0xFFFFu}, 0, 1},
    };
    for (const Case& c : cases) {
        std::uint8_t ovf = 0;
        EXPECT_EQ(dr_value_pos_to_q8(c.pos, &ovf), c.want) << c.pos.counts << " + " << c.pos.frac_q16 << "/65536";
        EXPECT_EQ(ovf, c.ovf) << c.pos.counts << " + " << c.pos.frac_q16 << "/65536";
    }
}

// dr_u64_shr_round flags a result that its rounding carries past 32 bits, and no other.
TEST(Fixed, UnsignedRoundingShiftFlagsACarryPast32Bits) {
    std::uint8_t ovf = 0;
    EXPECT_EQ(dr_value_u64_shr_round(dr_u64_t{1u, 0xFFFFFFFFu}, 1u, &ovf),
              0u);  // 0x1FFFFFFFF / 2 = 0xFFFFFFFF.8, odd: up, past 2^32
    EXPECT_EQ(ovf, 1u);
    ovf = 0;
    EXPECT_EQ(dr_value_u64_shr_round(dr_u64_t{1u, 0xFFFFFFFDu}, 1u, &ovf), 0xFFFFFFFEu);  // 0xFFFFFFFE.8, even: stays
    EXPECT_EQ(ovf, 0u);
    EXPECT_EQ(dr_value_u64_shr_round(dr_u64_t{0u, 0xFFFFFFFFu}, 0u, &ovf), 0xFFFFFFFFu);
    EXPECT_EQ(ovf, 0u);
    (void)dr_value_u64_shr_round(dr_u64_t{1u, 0u}, 0u, &ovf);
    EXPECT_EQ(ovf, 1u);
}

// dr_s64_shr_round's result must fit int32: +2^31 does not, whether exact or reached by a tie rounding up to even
// (the largest value that fits, INT32_MAX, is odd). The random sweep above rarely lands on 2^31 itself.
TEST(Fixed, SignedRoundingShiftFlagsPlusTwoToThe31) {
    std::uint8_t ovf = 0;
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(std::int64_t{1} << 32), 1u, &ovf), 0);  // exactly 2^31
    EXPECT_EQ(ovf, 1u);
    ovf = 0;
    EXPECT_EQ(dr_value_s64_shr_round(from_i64((std::int64_t{1} << 32) - 1), 1u, &ovf),
              0);  // 2^31 - 0.5: a tie, up to even
    EXPECT_EQ(ovf, 1u);
    ovf = 0;
    EXPECT_EQ(dr_value_s64_shr_round(from_i64((std::int64_t{1} << 32) - 2), 1u, &ovf), INT32_MAX);  // 2^31 - 1 fits
    EXPECT_EQ(ovf, 0u);
    EXPECT_EQ(dr_value_s64_shr_round(from_i64((std::int64_t{1} << 40) - 3 * 256), 9u, &ovf),
              INT32_MAX - 1);  // 2^31 - 1.5: even
    EXPECT_EQ(ovf, 0u);
    // The range is symmetric (dr_fixed.h): -2^31 is refused too, -(2^31 - 1) is not.
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(-(std::int64_t{1} << 32)), 1u, &ovf), 0);
    EXPECT_EQ(ovf, 1u);
    ovf = 0;
    EXPECT_EQ(dr_value_s64_shr_round(from_i64(-(std::int64_t{1} << 32) + 2), 1u, &ovf), -INT32_MAX);
    EXPECT_EQ(ovf, 0u);
}

// dr_mul_u32_u16_shr16 is floor(a * b / 2^16), exactly (its contract: truncated, for the tables' interpolation).
TEST(Fixed, ThirtyTwoBySixteenProductShiftedIsTruncatedExactly) {
    std::mt19937_64 rng(5);
    for (int i = 0; i < 200000; ++i) {
        const auto a = static_cast<std::uint32_t>(rng());
        const auto b = static_cast<std::uint16_t>(rng());
        ASSERT_EQ(dr_mul_u32_u16_shr16(a, b), static_cast<std::uint32_t>((std::uint64_t{a} * b) >> 16))
            << a << " " << b;
    }
    EXPECT_EQ(dr_mul_u32_u16_shr16(0xFFFFFFFFu, 0xFFFFu),
              0xFFFEFFFFu);                            // (2^32 - 1)(2^16 - 1) / 2^16 = 0xFFFEFFFF.0001
    EXPECT_EQ(dr_mul_u32_u16_shr16(1u, 0x8000u), 0u);  // a half: truncated, not rounded
    EXPECT_EQ(dr_mul_u32_u16_shr16(3u, 0xFFFFu), 2u);  // 2.99995 -> 2
}

// dr_pos_to_counts saturates at the int32 limits: a position in the last count below INT32_MAX + 1 that rounds up
// (above the half, or the half with INT32_MAX odd) gives INT32_MAX, not a wrapped INT32_MIN.
TEST(Motion, PositionToCountsSaturatesAtInt32Max) {
    EXPECT_EQ(dr_value_pos_to_counts(dr_pos_t{INT32_MAX, 0x7FFFu}), INT32_MAX);
    EXPECT_EQ(dr_value_pos_to_counts(dr_pos_t{INT32_MAX, 0x8000u}), INT32_MAX);  // tie, INT32_MAX odd: up, clamped
    EXPECT_EQ(dr_value_pos_to_counts(dr_pos_t{INT32_MAX, 0xFFFFu}), INT32_MAX);
    EXPECT_EQ(dr_value_pos_to_counts(dr_pos_t{INT32_MIN, 0x8000u}), INT32_MIN);  // tie, INT32_MIN even: stays
    EXPECT_EQ(dr_value_pos_to_counts(dr_pos_t{INT32_MIN, 0x8001u}), INT32_MIN + 1);
}

// The chord gain at INT32_MIN (half a turn, which dr_step never passes it: its rotation is clamped below) is the
// same as at INT32_MIN + 1: 2/pi, not a wrapped |INT32_MIN|.
TEST(Fixed, ChordGainAtHalfATurnIsTwoOverPi) {
    const std::uint32_t at_min = dr_chord_gain_q30(INT32_MIN);
    EXPECT_EQ(at_min, dr_chord_gain_q30(INT32_MIN + 1));
    EXPECT_NEAR(at_min / 1073741824.0, 2.0 / kPi, 2e-7);  // the table's interpolation error (docs/equations.md)
    EXPECT_EQ(dr_chord_gain_q30(INT32_MAX), at_min);
}

TEST(Motion, HeadingWrapsPastPlusMinus180ManyTimes) {
    // 40 turns each way: the binary angle wraps by itself and stays with the oracle.
    for (int sign : {+1, -1}) {
        const auto s = static_cast<std::int16_t>(50 * sign);
        const std::size_t n = static_cast<std::size_t>(40 * 2 * kPi * 1600 / 100);
        Fidelity f =
            run_both(repeat({{0, static_cast<std::int16_t>(-s + 3)}, {0, static_cast<std::int16_t>(s + 3)}}, n), 1600);
        EXPECT_LT(f.max_dtheta_deg, 1e-3);
        EXPECT_LT(f.max_dx, 0.05);
        EXPECT_LT(f.max_dy, 0.05);
    }
}

// ---------------------------------------------------------------- fidelity on random curvy traces

TEST(Fidelity, RandomCurvyTraceOf100000SamplesStaysWithinTwoCountsAndAHundredthOfADegree) {
    struct Case {
        std::uint32_t seed;
        std::uint16_t d;
        double noise;
    };
    for (const Case c : {Case{1, 1600, 0.0}, Case{2, 1600, 0.7}, Case{3, 400, 0.3}, Case{4, 6000, 0.0}}) {
        dr_test::CurvyTraceParams p;
        p.seed = c.seed;
        p.baseline_counts = c.d;
        p.extra_noise_counts = c.noise;
        p.max_turn_rad = 0.05 * 1600.0 / std::max<double>(c.d, 1600.0);
        const auto tr = dr_test::curvy_trace(p);
        ASSERT_EQ(tr.size(), 100000u);
        Fidelity f = run_both(tr, c.d);
        std::printf(
            "[fidelity] seed=%u D=%u noise=%.1f: max |dx|=%.4f |dy|=%.4f counts, max |dtheta|=%.6f deg; "
            "final (%.1f, %.1f) counts, %.1f turns\n",
            c.seed, c.d, c.noise, f.max_dx, f.max_dy, f.max_dtheta_deg, f.ref.x, f.ref.y, f.ref.theta / (2 * kPi));
        EXPECT_EQ(f.saturated, 0u);
        EXPECT_LE(f.max_dx, 2.0);
        EXPECT_LE(f.max_dy, 2.0);
        EXPECT_LE(f.max_dtheta_deg, 0.01);
    }
}

}  // namespace
