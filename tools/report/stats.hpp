// SPDX-License-Identifier: MIT
// drreport: statistics of repeated trials (the paper's Tables I and III): mean, sample variance (n - 1),
// standard deviation; the error of the mean against a known target. Header-only (see table.hpp).
#pragma once

#include <cmath>
#include <vector>

namespace drreport {

struct Summary {
    std::size_t n = 0;
    double mean = 0.0;
    double variance = 0.0;  // sample variance, divisor n - 1 (NaN when n = 1: undefined; JSON null, text "n/a")
    double stddev = 0.0;
    double min = 0.0, max = 0.0;
};

// Two passes in long double: the mean, then the sum of squared deviations (no cancellation).
inline Summary summarize(const std::vector<double>& v) {
    Summary s;
    s.n = v.size();
    if (v.empty()) return s;
    long double sum = 0.0L;
    s.min = s.max = v[0];
    for (double x : v) {
        sum += x;
        s.min = std::fmin(s.min, x);
        s.max = std::fmax(s.max, x);
    }
    const long double mean = sum / static_cast<long double>(v.size());
    long double ss = 0.0L;
    for (double x : v) ss += (x - mean) * (x - mean);
    s.mean = static_cast<double>(mean);
    s.variance = v.size() > 1 ? static_cast<double>(ss / static_cast<long double>(v.size() - 1)) : std::nan("");
    s.stddev = std::sqrt(s.variance);
    return s;
}

// The same statistics of the values scaled by k (e.g. counts -> inches, k = 1 / cpi): mean and std scale by
// |k|, the variance by k^2.
inline Summary scaled(const Summary& s, double k) {
    Summary o = s;
    o.mean = s.mean * k;
    o.variance = s.variance * k * k;
    o.stddev = s.stddev * std::fabs(k);
    o.min = k >= 0 ? s.min * k : s.max * k;
    o.max = k >= 0 ? s.max * k : s.min * k;
    return o;
}

}  // namespace drreport
