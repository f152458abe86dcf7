// SPDX-License-Identifier: MIT
// The two-pass block step (tools/common/step_block.hpp) against dr_step, sample by sample in order: on millions of
// random samples (random headings and baselines, readings at and beyond each of the fast path's bounds), the block's
// heading change, displacement, saturated-step count and largest residual must be dr_step's, bit for bit, with the
// scalar passes and with the AVX2 ones.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "dead_reckoning.h"
#include "dr_tables.h"
#include "step_block.hpp"

namespace {

using drtool::stepblock::Isa;
namespace sb = drtool::stepblock;

struct Block {
    std::vector<std::int16_t> xl, yl, xr, yr;
    void push(int a, int b, int c, int d) {
        xl.push_back(static_cast<std::int16_t>(a));
        yl.push_back(static_cast<std::int16_t>(b));
        xr.push_back(static_cast<std::int16_t>(c));
        yr.push_back(static_cast<std::int16_t>(d));
    }
};

// The kinds of readings: each puts many samples at or just beyond one of dr_step's fast-path bounds. kOutliers:
// curvy samples with one in 40 of another kind (the table path next to the others); kWrap: readings whose 16-bit
// sums and differences wrap to small values (-32768 + -32768 = 0).
enum class Kind { kCurvy, kReadingBound, kSumBound, kStraightTurn, kAnyInt16, kMixed, kOutliers, kWrap };

void fill(Block& b, std::size_t n, Kind kind, std::uint16_t d, std::mt19937_64& rng) {
    auto u = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    for (std::size_t i = 0; i < n; ++i) {
        Kind k = kind;
        if (k == Kind::kMixed) k = static_cast<Kind>(u(0, 4));
        if (k == Kind::kOutliers) k = (u(0, 39) == 0) ? static_cast<Kind>(u(1, 4)) : (u(0, 15) == 0 ? Kind::kWrap : Kind::kCurvy);
        switch (k) {
        case Kind::kCurvy: {
            const int fx = u(-3, 3), fy = u(-60, 60), t = u(-8, 8);
            b.push(fx + u(-1, 1), fy - t, fx + u(-1, 1), fy + t);
            break;
        }
        case Kind::kReadingBound:  // -256..257 around the readings' bounds -255..256
            b.push(u(-256, 257), u(-256, 257), u(-256, 257), u(-256, 257));
            break;
        case Kind::kSumBound: {  // |S_x| + |S_y| at 254..256
            const int sx = u(-256, 256);
            const int rest = u(254, 256) - std::abs(sx);
            const int sy = (u(0, 1) != 0 ? 1 : -1) * std::abs(rest);
            const int xl = u(-128, 128), yl = u(-128, 128);
            b.push(xl, yl, sx - xl, sy - yl);
            break;
        }
        case Kind::kStraightTurn: {  // x_r = x_l, |y_r - y_l| up to 511: |dtheta| around pi/16 for D up to ~2600
            const int x = u(-255, 256);
            const int a = u(-255, 256), c = u(-255, 256);
            (void)d;
            b.push(x, a, x, c);
            break;
        }
        case Kind::kWrap: {  // x_l = x_r (or y) with x_l + x_r = 0 or +-2 modulo 2^16, the other axis small
            const int big[] = {-32768, -32767, 32767};
            const int w = big[u(0, 2)], s0 = u(-20, 20), s1 = u(-20, 20);
            if (u(0, 1) != 0) {
                b.push(w, s0, w, s1);
            } else {
                b.push(s0, w, s1, w);
            }
            break;
        }
        default:
            b.push(u(-32768, 32767), u(-32768, 32767), u(-32768, 32767), u(-32768, 32767));
            break;
        }
    }
}

struct Result {
    std::int64_t x_q16 = 0, y_q16 = 0;
    std::uint64_t heading48 = 0;
    unsigned long long saturated = 0;
    std::int32_t max_res = 0;
};

Result sequential(const dr_config_t& cfg, const Block& b, std::uint64_t heading48) {
    dr_pose_t p;
    dr_pose_reset(&p);
    p.heading_bam32 = static_cast<std::uint32_t>(heading48 >> 16);
    p.heading_frac_q16 = static_cast<std::uint16_t>(heading48 & 0xFFFFu);
    Result r;
    for (std::size_t i = 0; i < b.xl.size(); ++i) {
        const dr_mouse_counts_t l{b.xl[i], b.yl[i]}, rr{b.xr[i], b.yr[i]};
        if (dr_step(&cfg, &p, &l, &rr, nullptr) != DR_STEP_OK) ++r.saturated;
        const std::int32_t res = std::abs(static_cast<std::int32_t>(b.xr[i]) - b.xl[i]);
        if (res > r.max_res) r.max_res = res;
    }
    r.x_q16 = static_cast<std::int64_t>(p.x.counts) * 65536 + p.x.frac_q16;
    r.y_q16 = static_cast<std::int64_t>(p.y.counts) * 65536 + p.y.frac_q16;
    r.heading48 = (static_cast<std::uint64_t>(p.heading_bam32) << 16) | p.heading_frac_q16;
    return r;
}

Result two_pass(const dr_config_t& cfg, const Block& b, std::uint64_t heading48, Isa isa, std::size_t* fast_rows) {
    const std::size_t n = b.xl.size();
    std::vector<std::uint64_t> d48(n);
    std::vector<std::int32_t> d32(n);
    std::vector<std::uint8_t> fast(n);
    const sb::Rows rows{b.xl.data(), b.yl.data(), b.xr.data(), b.yr.data(), n};
    const sb::Scratch s{d48.data(), d32.data(), fast.data()};
    const sb::Headings h = sb::heading_changes(cfg, rows, s, isa);
    const sb::Displacements d = sb::displacements(cfg, rows, s, heading48, isa);
    Result r;
    r.x_q16 = d.dx_q16;
    r.y_q16 = d.dy_q16;
    r.heading48 = (heading48 + h.sum48) & sb::kMask48;
    r.saturated = h.saturated;
    r.max_res = h.max_abs_residual;
    for (const std::uint8_t f : fast) *fast_rows += f;
    return r;
}

void check_kind(Kind kind, std::size_t total_rows, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    const std::uint16_t baselines[] = {16, 17, 40, 100, 400, 1600, 2600, 10000, 65535};
    std::vector<Isa> isas = {Isa::kScalar};
    if (sb::best_isa() != Isa::kScalar) isas.push_back(sb::best_isa());
    std::size_t done = 0, fast_rows = 0, blocks = 0;
    while (done < total_rows) {
        const std::uint16_t d = (rng() % 4 == 0) ? static_cast<std::uint16_t>(16 + rng() % 65520) : baselines[rng() % 9];
        dr_config_t cfg{};
        ASSERT_EQ(dr_config_init(&cfg, d), DR_CONFIG_OK);
        // up to 2000 samples: position sums stay far inside int32 counts even for readings of 32767
        const std::size_t n = (rng() % 8 == 0) ? rng() % 17 : 1 + rng() % 2000;
        Block b;
        fill(b, n, kind, d, rng);
        const std::uint64_t h0 = rng() & sb::kMask48;
        const Result want = sequential(cfg, b, h0);
        for (const Isa isa : isas) {
            const Result got = two_pass(cfg, b, h0, isa, &fast_rows);
            ASSERT_EQ(got.heading48, want.heading48) << "D=" << d << " n=" << n << " isa=" << static_cast<int>(isa);
            ASSERT_EQ(got.x_q16, want.x_q16) << "D=" << d << " n=" << n << " isa=" << static_cast<int>(isa);
            ASSERT_EQ(got.y_q16, want.y_q16) << "D=" << d << " n=" << n << " isa=" << static_cast<int>(isa);
            ASSERT_EQ(got.saturated, want.saturated) << "D=" << d << " n=" << n;
            ASSERT_EQ(got.max_res, want.max_res) << "D=" << d << " n=" << n;
        }
        done += n;
        ++blocks;
    }
    // the AVX2 passes must take most in-range samples themselves (not hand them all to the core)
    if (isas.size() > 1 && (kind == Kind::kCurvy || kind == Kind::kOutliers)) {
        // (small D turns too fast for it; the n % 8 last go to dr_step; an outlier's group of 8 too, in part)
        EXPECT_GT(fast_rows, kind == Kind::kCurvy ? done * 3 / 4 : done * 2 / 3);
    }
}

TEST(StepBlock, CurvySamplesMatchDrStep) { check_kind(Kind::kCurvy, 2'000'000, 1); }
TEST(StepBlock, ReadingsAtTheFastPathBoundsMatchDrStep) { check_kind(Kind::kReadingBound, 1'000'000, 2); }
TEST(StepBlock, SumsAtTheFastPathBoundMatchDrStep) { check_kind(Kind::kSumBound, 1'000'000, 3); }
TEST(StepBlock, StraightTurnsAroundPiOver16MatchDrStep) { check_kind(Kind::kStraightTurn, 1'000'000, 4); }
TEST(StepBlock, AnyInt16ReadingsMatchDrStep) { check_kind(Kind::kAnyInt16, 500'000, 5); }
TEST(StepBlock, MixedSamplesMatchDrStep) { check_kind(Kind::kMixed, 1'000'000, 6); }
TEST(StepBlock, CurvySamplesWithOutliersMatchDrStep) { check_kind(Kind::kOutliers, 1'500'000, 7); }
TEST(StepBlock, WrappingInt16ReadingsMatchDrStep) { check_kind(Kind::kWrap, 300'000, 8); }

// The heading-change table, entry by entry: dr_eq6_dtheta_bam48 and dr_eq6_dtheta_bam32's rounding for x_r - x_l =
// +-b and y_r - y_l = dy; box_dy the largest bound within dr_step's fast path. Configurations alternate, so each
// lookup after the first rebuilds the table.
TEST(StepBlock, DthetaTableIsTheCoresHeadingChange) {
    std::mt19937_64 rng(9);
    std::vector<std::uint16_t> baselines = {16, 17, 40, 100, 400, 1600, 2600, 10000, 65535, 1600, 16};
    for (int k = 0; k < 20; ++k) baselines.push_back(static_cast<std::uint16_t>(16 + rng() % 65520));
    for (const std::uint16_t d : baselines) {
        dr_config_t cfg{};
        ASSERT_EQ(dr_config_init(&cfg, d), DR_CONFIG_OK);
        const sb::DthetaTable& t = sb::dtheta_table(cfg);
        ASSERT_GE(t.box_dy, 0) << "D=" << d;
        ASSERT_LE(t.box_dy, 127) << "D=" << d;
        bool box_is_largest = t.box_dy == 127;
        for (int b = 0; b <= sb::DthetaTable::kMaxB; ++b) {
            for (int dy = -128; dy <= 127; ++dy) {
                const std::uint64_t e = t.e[static_cast<unsigned>(b) * 256u + (static_cast<unsigned>(dy) & 0xFFu)];
                for (const int dx : {b, -b}) {
                    std::uint8_t sat = 0, sat32 = 0;
                    dr_u64_t v;
                    dr_eq6_dtheta_bam48(&cfg, dx, dy, &v, &sat);
                    const std::uint64_t v48 = ((static_cast<std::uint64_t>(v.hi) << 32) | v.lo) & sb::kMask48;
                    const std::int32_t d32 = dr_eq6_dtheta_bam32(&cfg, dx, dy, &sat32);
                    ASSERT_EQ(e & sb::kMask48, v48) << "D=" << d << " dx=" << dx << " dy=" << dy;
                    ASSERT_EQ(static_cast<std::uint32_t>((e >> 16) + (e >> 48)), static_cast<std::uint32_t>(d32)) << "D=" << d << " dx=" << dx << " dy=" << dy;
                    ASSERT_LE(e >> 48, 1u);
                    const bool fast = sat == 0 && std::abs(static_cast<std::int64_t>(d32)) < 0x08000000;
                    if (std::abs(dy) <= t.box_dy) {
                        ASSERT_TRUE(fast) << "D=" << d << " dx=" << dx << " dy=" << dy;
                    } else if (std::abs(dy) == t.box_dy + 1 && !fast) {
                        box_is_largest = true;
                    }
                }
            }
        }
        EXPECT_TRUE(box_is_largest) << "D=" << d << " box_dy=" << t.box_dy;
    }
}

// The sin/cos rows, entry by entry, from the core's table.
TEST(StepBlock, SinCosTableIsTheCoresSineNodes) {
    const sb::SinCosTable& t = sb::sin_cos_table();
    for (unsigned i = 0; i < 512; ++i) {
        EXPECT_EQ(t.e[i][0], dr_sin_q24[i]) << i;
        EXPECT_EQ(t.e[i][1], static_cast<std::uint16_t>(dr_sin_q24[i + 1] - dr_sin_q24[i])) << i;
        EXPECT_EQ(t.e[i][2], dr_sin_q24[512 - i]) << i;
        EXPECT_EQ(t.e[i][3], static_cast<std::uint16_t>(dr_sin_q24[512 - i] - dr_sin_q24[511 - i])) << i;
    }
}

}  // namespace
