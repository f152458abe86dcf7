/* SPDX-License-Identifier: MIT */
/* dr_fixed64_ops.c: 32 x 32 -> 64 bit products, 64-bit negation, sums and the signed rounding shift. Not on the
 * per-sample path (the tests, dr_eq6_dtheta_bam48); a file of its own so that an image links it only when something
 * calls it. */
#include "dr_fixed.h"

#include "dr_fixed_inline.h"

void dr_mul_u32_u32(uint32_t a, uint32_t b, dr_u64_t DR_RAM *product)
{
    uint16_t al = (uint16_t)(a & 0xFFFFu);
    uint16_t ah = (uint16_t)(a >> 16);
    uint16_t bl = (uint16_t)(b & 0xFFFFu);
    uint16_t bh = (uint16_t)(b >> 16);
    uint32_t ll = dr_mul_u16_u16(al, bl);
    uint32_t lh = dr_mul_u16_u16(al, bh);
    uint32_t hl = dr_mul_u16_u16(ah, bl);
    uint32_t hh = dr_mul_u16_u16(ah, bh);
    /* mid = lh + hl may carry into bit 32. */
    uint32_t mid = lh + hl;
    uint32_t mid_carry = (mid < lh) ? 1u : 0u;
    uint32_t lo = ll + (mid << 16);
    product->hi = hh + (mid >> 16) + (mid_carry << 16) + ((lo < ll) ? 1u : 0u);
    product->lo = lo;
}

void dr_u64_neg(const dr_u64_t DR_RAM *v, dr_u64_t DR_RAM *neg)
{
    uint32_t lo = v->lo;
    neg->hi = 0u - v->hi - ((lo != 0u) ? 1u : 0u);
    neg->lo = 0u - lo;
}

void dr_mul_s32_u32(int32_t a, uint32_t b, dr_u64_t DR_RAM *product)
{
    dr_mul_u32_u32(dr_u32_abs_inl(a), b, product);
    if (a < 0) {
        dr_u64_neg(product, product);
    }
}

void dr_mul_s32_s32(int32_t a, int32_t b, dr_u64_t DR_RAM *product)
{
    dr_mul_u32_u32(dr_u32_abs_inl(a), dr_u32_abs_inl(b), product);
    if ((a < 0) != (b < 0)) {
        dr_u64_neg(product, product);
    }
}

void dr_u64_sub(const dr_u64_t DR_RAM *a, const dr_u64_t DR_RAM *b, dr_u64_t DR_RAM *diff)
{
    uint32_t alo = a->lo;
    uint32_t blo = b->lo;
    diff->hi = a->hi - b->hi - ((alo < blo) ? 1u : 0u);
    diff->lo = alo - blo;
}

void dr_u64_add(const dr_u64_t DR_RAM *a, const dr_u64_t DR_RAM *b, dr_u64_t DR_RAM *sum)
{
    uint32_t lo = a->lo + b->lo;
    sum->hi = a->hi + b->hi + ((lo < a->lo) ? 1u : 0u);
    sum->lo = lo;
}

int32_t dr_s64_shr_round(const dr_u64_t DR_RAM *v, uint8_t shift, uint8_t DR_RAM *overflow)
{
    /* Work on the magnitude: rounding ties to even is symmetric under negation. */
    uint8_t negative = (uint8_t)((v->hi >> 31) & 1u);
    dr_u64_t m;
    uint8_t ovf = 0u;
    uint32_t mag;
    if (negative != 0u) {
        dr_u64_neg(v, &m);
    } else {
        m.hi = v->hi;
        m.lo = v->lo;
    }
    mag = dr_u64_shr_round(&m, shift, &ovf);
    if (ovf != 0u || mag > 0x7FFFFFFFu) {
        *overflow = 1u;
        return 0;
    }
    return negative ? -(int32_t)mag : (int32_t)mag;
}
