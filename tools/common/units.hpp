// SPDX-License-Identifier: MIT
// Host-side conversions of the core's fixed-point formats to degrees, radians, inches and mm.
#pragma once

#include <cmath>
#include <cstdint>

#include "dead_reckoning.h"

namespace drtool {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kMmPerInch = 25.4;
// Counts per inch of a mouse (a trace's `# cpi=`, every --cpi): beyond any sensor either way.
inline constexpr double kMinCpi = 1.0, kMaxCpi = 100000.0;
// A sample rate (a trace's `# sample_hz=`, --sample-hz): up to 1 MHz, so that sample times in whole
// microseconds stay strictly increasing.
inline constexpr double kMinSampleHz = 0.001, kMaxSampleHz = 1e6;

// Position (counts + frac/65536) as a double, exact.
inline double pos_to_counts(const dr_pos_t& p) { return static_cast<double>(p.counts) + p.frac_q16 / 65536.0; }

// A heading binary angle (2^32 per turn) in (-180, 180] degrees / (-pi, pi] radians.
inline double bam32_to_deg(std::uint32_t bam) {
    double d = static_cast<double>(static_cast<std::int32_t>(bam)) * (360.0 / 4294967296.0);
    return d == -180.0 ? 180.0 : d;
}
inline double bam32_to_rad(std::uint32_t bam) { return bam32_to_deg(bam) * (kPi / 180.0); }
// A signed step angle (|v| < 2^31) in degrees / radians.
inline double dbam32_to_deg(std::int32_t v) { return static_cast<double>(v) * (360.0 / 4294967296.0); }
inline double dbam32_to_rad(std::int32_t v) { return static_cast<double>(v) * (2.0 * kPi / 4294967296.0); }
// Nearest binary angle of an angle in degrees (any value; wraps).
inline std::uint32_t deg_to_bam32(double deg) {
    double turns = deg / 360.0;
    turns -= std::floor(turns);
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround(turns * 4294967296.0)) & 0xFFFFFFFFu);
}
// Wraps an angle in degrees to (-180, 180].
inline double wrap_deg(double deg) {
    double w = std::fmod(deg, 360.0);
    if (w <= -180.0) w += 360.0;
    if (w > 180.0) w -= 360.0;
    return w;
}

inline double counts_to_in(double counts, double cpi) { return counts / cpi; }
inline double counts_to_mm(double counts, double cpi) { return counts * kMmPerInch / cpi; }
inline double q14_to_counts(std::int32_t v) { return static_cast<double>(v) / 16384.0; }

}  // namespace drtool
