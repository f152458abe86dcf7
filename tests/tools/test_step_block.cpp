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

// The kinds of readings: each puts many samples at or just beyond one of dr_step's fast-path bounds.
enum class Kind { kCurvy, kReadingBound, kSumBound, kStraightTurn, kAnyInt16, kMixed };

void fill(Block& b, std::size_t n, Kind kind, std::uint16_t d, std::mt19937_64& rng) {
    auto u = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    for (std::size_t i = 0; i < n; ++i) {
        Kind k = kind;
        if (k == Kind::kMixed) k = static_cast<Kind>(u(0, 4));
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
    if (isas.size() > 1 && kind == Kind::kCurvy) {
        EXPECT_GT(fast_rows, done * 3 / 4);  // (small D turns too fast for it; the n % 8 last go to dr_step)
    }
}

TEST(StepBlock, CurvySamplesMatchDrStep) { check_kind(Kind::kCurvy, 2'000'000, 1); }
TEST(StepBlock, ReadingsAtTheFastPathBoundsMatchDrStep) { check_kind(Kind::kReadingBound, 1'000'000, 2); }
TEST(StepBlock, SumsAtTheFastPathBoundMatchDrStep) { check_kind(Kind::kSumBound, 1'000'000, 3); }
TEST(StepBlock, StraightTurnsAroundPiOver16MatchDrStep) { check_kind(Kind::kStraightTurn, 1'000'000, 4); }
TEST(StepBlock, AnyInt16ReadingsMatchDrStep) { check_kind(Kind::kAnyInt16, 500'000, 5); }
TEST(StepBlock, MixedSamplesMatchDrStep) { check_kind(Kind::kMixed, 1'000'000, 6); }

}  // namespace
