// SPDX-License-Identifier: MIT
// The core's step over a block of samples, split so that blocks can be stepped in parallel (docs/replay-fast.md):
// a sample's heading change depends on its readings only, and its displacement on its readings and the heading
// before it; the position update is an exact add while the int32 count range is not left. So a block is stepped in
// two passes: heading_changes() (the 48-bit heading change from the block's start to each sample, and in all), then,
// once the heading at the block's start is known, displacements() (their sum, Q16 counts; no sample waits for
// another). Each pass gives the same bits as dr_step() on the same samples, with an AVX2 form of dr_step's fast path
// (8 samples per vector; heading changes of small reading differences from a table of dr_eq6_dtheta_bam48) where the
// CPU has AVX2 and a scalar one (dr_eq6_dtheta_bam48, dr_step) everywhere else and for the samples outside it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "dead_reckoning.h"

namespace drtool::stepblock {

// Instruction set of the passes. Both give the same bits; kAvx2 only where the CPU has it (best_isa()).
enum class Isa { kScalar, kAvx2 };
Isa best_isa();  // kAvx2 when the CPU supports AVX2, else kScalar

constexpr std::uint64_t kMask48 = (std::uint64_t{1} << 48) - 1u;  // headings and heading changes: modulo 2^48

// A block of samples as four arrays (n entries each).
struct Rows {
    const std::int16_t* left_dx;
    const std::int16_t* left_dy;
    const std::int16_t* right_dx;
    const std::int16_t* right_dy;
    std::size_t n;
};

// Per-sample results of the first pass that the second one reads (n entries each).
struct Scratch {
    std::uint64_t* dtheta48;  // the heading change from the block's start to sample i's start (the sum of samples
                              // 0..i-1's), 2^-48 turn, modulo 2^48 (bits 48..63: not part of it)
    std::int32_t* dtheta32;   // dr_step's dtheta_bam32 for a fast-path sample (fast == 1), else not used
    std::uint8_t* fast;       // 1: the sample takes dr_step's fast path in the AVX2 second pass
};

struct Headings {
    std::uint64_t sum48 = 0;             // sum of the heading changes modulo 2^48
    unsigned long long saturated = 0;    // samples whose rotation saturated (DR_STEP_ROTATION_SATURATED)
    std::int32_t max_abs_residual = 0;   // max |x_r - x_l|, counts
};
Headings heading_changes(const dr_config_t& cfg, const Rows& rows, const Scratch& s, Isa isa);

struct Displacements {
    std::int64_t dx_q16 = 0, dy_q16 = 0;        // sums of the displacements, counts * 2^16
    std::uint64_t abs_dx_q16 = 0, abs_dy_q16 = 0;  // sums of their magnitudes (the saturation bound)
};
// heading48: the heading before the block's first sample (heading_bam32 * 2^16 + heading_frac_q16). Exact (the
// same as dr_step's position update) as long as no partial sum leaves the int32 count range: the caller checks
// |position at the block start| + abs_* against it.
Displacements displacements(const dr_config_t& cfg, const Rows& rows, const Scratch& s, std::uint64_t heading48, Isa isa);

// The AVX2 first pass's heading changes for one configuration, from the core's own functions: entry b * 256 +
// (dy & 0xFF), for b = |x_r - x_l| <= kMaxB and dy = y_r - y_l in -128..127, holds dr_eq6_dtheta_bam48(cfg, b, dy)
// modulo 2^48 in bits 0..47 and, in bit 48, dr_eq6_dtheta_bam32(cfg, b, dy) - (bits 16..47) (its rounding: 0 or 1).
// box_dy: every entry with |dy| <= box_dy (0..127) has |dtheta_bam32| < pi/16 and no saturation (dr_step's fast-path
// bound), so readings with b <= kMaxB, |dy| <= box_dy and |S_x| + |S_y| <= 255 take the fast path.
struct DthetaTable {
    static constexpr int kMaxB = 7;
    static constexpr std::size_t kEntries = (kMaxB + 1) * 256;
    std::uint64_t e[kEntries];
    int box_dy = -1;
    dr_config_t cfg{};
};
const DthetaTable& dtheta_table(const dr_config_t& cfg);  // built on first use per configuration and thread

// dr_step's fast-path sin and cos nodes per quadrant-local interval i (0..511), from dr_sin_q24: sin[i],
// (uint16) (sin[i + 1] - sin[i]), sin[512 - i], (uint16) (sin[512 - i] - sin[511 - i]) (Q24).
struct SinCosTable {
    alignas(16) std::uint32_t e[512][4];
};
const SinCosTable& sin_cos_table();

}  // namespace drtool::stepblock
