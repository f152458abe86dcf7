// SPDX-License-Identifier: MIT
// The parallel replay of a regular trace file (docs/replay-fast.md): all or nothing. It takes only a strict subset of
// trace format v1 (below); on anything else anywhere in the file, or a position that could reach the int32 count
// limits, it gives up and the caller replays the file sequentially from the start (TraceReader + Replayer), so that
// every message, warning and error stays that path's. When it succeeds its result is the sequential replay's, bit for
// bit (the tests compare the two).
//
// The subset, after the header row (TraceReader has read the metadata and the header): columns only `seq` and the four
// count columns, in any order; every line exactly one field per column, separated by ',' and ended by '\n' (no '\r',
// no blank or '#' line, no blanks, the file ends with '\n'); counts -?[0-9]+ without leading zeros (nor "-0"), in
// int16; seq [0-9]{1,18} without leading zeros, each row's the previous row's + 1; at least one row.
//
// How: the mmapped file is cut into blocks (FastReplayOptions::block_bytes) at line ends, parsed in order by whichever
// thread is free. Per block: parse, each sample's heading change and their sum (stepblock::heading_changes); once the
// heading at the block's start is known (the previous block's start + its sum), the displacements from it
// (stepblock::displacements), by the first thread free for it; at most 2 blocks per thread wait between the two. The final
// position is the sum of the displacements (an exact add); it is kept only if no block can have reached the int32
// count range: |position at its start| + sum of |displacement| < 2^31 - 2^24 counts on each axis.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dead_reckoning.h"

namespace drtool {

struct FastReplayResult {
    unsigned long long samples = 0;
    dr_pose_t pose{};                     // the final pose, as dr_step leaves it
    unsigned long long saturated = 0;     // steps with a status other than DR_STEP_OK
    std::int32_t max_abs_residual = 0;    // max |x_r - x_l|, counts
};

struct FastReplayOptions {
    unsigned threads = 0;  // 0: one per CPU (at most 8)
    std::size_t block_bytes = std::size_t{1} << 19;
    bool allow_simd = true;  // false: the scalar passes (the same bits; for tests and measurements)
};

// The replay of `path` (a regular file) from the line after header_line (the header row's 1-based line number) with
// the header's columns, by the core configured in cfg; nullopt, with the reason in *why_not, when the file is not in
// the subset (then nothing has been written anywhere).
std::optional<FastReplayResult> replay_fast(const std::string& path, unsigned long header_line, const std::vector<std::string>& columns,
                                            const dr_config_t& cfg, std::string* why_not, const FastReplayOptions& opt = {});

}  // namespace drtool
