// SPDX-License-Identifier: MIT
// Value-returning forms of the core's pointer-only helpers (dead_reckoning.h, dr_fixed.h), for tests written in
// C++. The core itself passes no struct by value: SDCC's PIC18 port accepts none.
#pragma once

#include <cstdint>

#include "dead_reckoning.h"
#include "dr_fixed.h"

inline dr_u64_t dr_value_mul_u32_u32(std::uint32_t a, std::uint32_t b) {
    dr_u64_t r;
    dr_mul_u32_u32(a, b, &r);
    return r;
}
inline dr_u64_t dr_value_mul_s32_u32(std::int32_t a, std::uint32_t b) {
    dr_u64_t r;
    dr_mul_s32_u32(a, b, &r);
    return r;
}
inline dr_u64_t dr_value_mul_s32_s32(std::int32_t a, std::int32_t b) {
    dr_u64_t r;
    dr_mul_s32_s32(a, b, &r);
    return r;
}
inline std::int32_t dr_value_s64_shr_round(dr_u64_t v, std::uint8_t shift, std::uint8_t* overflow) {
    return dr_s64_shr_round(&v, shift, overflow);
}
inline std::uint32_t dr_value_u64_shr_round(dr_u64_t v, std::uint8_t shift, std::uint8_t* overflow) {
    return dr_u64_shr_round(&v, shift, overflow);
}
inline dr_u64_t dr_value_eq6_dtheta_bam48(const dr_config_t* cfg, std::int32_t dx_counts, std::int32_t dy_counts,
                                          std::uint8_t* saturated) {
    dr_u64_t r;
    dr_eq6_dtheta_bam48(cfg, dx_counts, dy_counts, &r, saturated);
    return r;
}
inline std::int32_t dr_value_pos_to_q8(dr_pos_t pos, std::uint8_t* overflow) { return dr_pos_to_q8(&pos, overflow); }
inline std::int32_t dr_value_pos_to_counts(dr_pos_t pos) { return dr_pos_to_counts(&pos); }
