// SPDX-License-Identifier: MIT
// ps2_capture_expect.hpp: what the capture tests compare of a decoded capture.
#pragma once

#include <utility>
#include <vector>

#include "ps2_capture.hpp"

namespace ps2test {

// The (direction, byte) of every frame decoded without a line error, in order.
inline std::vector<std::pair<char, int>> decoded_frames(const ps2sim::CaptureResult& r) {
    std::vector<std::pair<char, int>> v;
    for (const auto& f : r.frames)
        if (f.error == PS2_SNIFF_OK) v.emplace_back(f.dir, f.byte);
    return v;
}

}  // namespace ps2test
