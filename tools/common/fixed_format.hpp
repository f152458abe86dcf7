// SPDX-License-Identifier: MIT
// Writes a double in fixed notation with a given number of decimals, exactly as printf's "%.<N>f" in the
// C locale (the correctly rounded decimal of the binary value, ties to even, a '-' for any negative value
// or -0), but several times faster: the replay output's doubles went through printf at ~250 ns each and
// std::to_chars at ~50 ns; this takes 20-30 ns (5 and 9 decimals, g++ -O2, measured 13 Dec 2026).
// tests/tools/test_trace_io.cpp (FixedFormat.*) compares it with printf.
#pragma once

#include <bit>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace drtool {

__extension__ typedef unsigned __int128 FixedFormatU128;  // g++/clang: exact 53 x 30-bit products

// A finite double in fixed notation needs at most 309 integer digits, a sign, a point and the decimals.
inline constexpr std::size_t kFixedMaxChars = 352;

// Writes v with Decimals (0..9) decimals at p (room for kFixedMaxChars); returns the end.
template <int Decimals>
char* put_fixed(char* p, double v) {
    static_assert(Decimals >= 0 && Decimals <= 9, "10^Decimals must fit 30 bits");
    constexpr std::uint64_t kScale = [] {
        std::uint64_t s = 1;
        for (int i = 0; i < Decimals; ++i) s *= 10;
        return s;
    }();
    // |v| = mant * 2^exp2 exactly.
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    const bool negative = (bits >> 63) != 0;
    const unsigned biased = static_cast<unsigned>(bits >> 52) & 0x7FFu;
    std::uint64_t mant = bits & ((std::uint64_t{1} << 52) - 1);
    int exp2 = -1074;
    if (biased != 0) {
        mant |= std::uint64_t{1} << 52;
        exp2 = static_cast<int>(biased) - 1075;
    }
    std::uint64_t n = 0;  // |v| * 10^Decimals rounded to an integer, ties to even
    if (biased == 0x7FF || exp2 >= 0) {
        // inf, nan, or |v| >= 2^52 (an integer, far outside the replay's range): the general routine.
        return std::to_chars(p, p + kFixedMaxChars, v, std::chars_format::fixed, Decimals).ptr;
    }
    if (exp2 > -128) {
        // The exact product mant * 10^Decimals < 2^83, then shifted right by -exp2 (1..127) bits.
        const FixedFormatU128 prod = static_cast<FixedFormatU128>(mant) * kScale;
        const unsigned shift = static_cast<unsigned>(-exp2);
        const FixedFormatU128 q = prod >> shift;
        if ((q >> 63) != 0) return std::to_chars(p, p + kFixedMaxChars, v, std::chars_format::fixed, Decimals).ptr;
        const FixedFormatU128 rem = prod & ((static_cast<FixedFormatU128>(1) << shift) - 1);
        const FixedFormatU128 half = static_cast<FixedFormatU128>(1) << (shift - 1);
        n = static_cast<std::uint64_t>(q);
        if (rem > half || (rem == half && (n & 1u) != 0)) ++n;
    }  // else |v| < 2^-74: it rounds to 0 at any of these precisions
    if (negative) *p++ = '-';
    p = std::to_chars(p, p + 24, n / kScale).ptr;
    if constexpr (Decimals > 0) {
        *p++ = '.';
        std::uint64_t frac = n % kScale;
        for (int i = Decimals - 1; i >= 0; --i) {
            p[i] = static_cast<char>('0' + frac % 10);
            frac /= 10;
        }
        p += Decimals;
    }
    return p;
}

}  // namespace drtool
