/* SPDX-License-Identifier: MIT */
/* dr_fixed.c: the 16 x 16 products, the Q30 product and the rounded dot product (the C references of the PIC18's
 * assembly primitives, compiled out where DR_MUL_U16_ASM = 1), and small 32-bit helpers. The 64-bit helpers are in
 * dr_fixed64.c, dr_fixed64_ops.c and dr_fixed_mul32.c: each image links only the files it calls (docs/pic18.md). */
#include "dr_fixed.h"

#include "dr_fixed_inline.h"

/* C99 leaves the right shift of a negative value to the implementation; gcc, clang, avr-gcc and XC8
 * all shift arithmetically (floor). This fails to compile on a compiler that does not. */
typedef char dr_fixed_requires_arithmetic_right_shift[((-8L >> 1) == -4L && (-1L >> 5) == -1L) ? 1 : -1];

int32_t dr_s32_shr_round(int32_t x, uint8_t shift)
{
    int32_t q;
    uint32_t rem;
    uint32_t half;
    if (shift == 0u) {
        return x;
    }
    q = dr_s32_asr_inl(x, shift);
    /* rem = x - q * 2^shift in [0, 2^shift), computed modulo 2^32. */
    rem = (uint32_t)x - ((uint32_t)q << shift);
    half = (uint32_t)1u << (shift - 1u);
    if (rem > half || (rem == half && (((uint32_t)q & 1u) != 0u))) {
        q += 1;
    }
    return q;
}

#if !defined(DR_MUL_U16_ASM)
uint32_t dr_mul_u16_u16(uint16_t a, uint16_t b)
{
    return (uint32_t)a * b;
}
#endif

#if !defined(DR_MUL_U16_ASM)
int32_t dr_mul_u16_s16(uint16_t a, int16_t b)
{
    /* a * b = a * (b mod 2^16) - (b < 0 ? a * 2^16 : 0); |a * b| < 2^31. */
    uint32_t p = dr_mul_u16_u16(a, (uint16_t)b);
    if (b < 0) {
        p -= (uint32_t)a << 16;
    }
    return (int32_t)p;
}

int32_t dr_mul_s16_s16(int16_t a, int16_t b)
{
    /* The same with both signs: also - (a < 0 ? b mod 2^16 * 2^16 : 0), modulo 2^32 (|a * b| <= 2^30). */
    uint32_t p = (uint32_t)dr_mul_u16_s16((uint16_t)a, b);
    if (a < 0) {
        p -= (uint32_t)(uint16_t)b << 16;
    }
    return (int32_t)p;
}
#endif

#if !defined(DR_MUL_U16_ASM)
uint32_t dr_mul_u31_u31_shr30_round(uint32_t a, uint32_t b)
{
    uint16_t ah = (uint16_t)(a >> 16);
    uint16_t al = (uint16_t)(a & 0xFFFFu);
    uint16_t bh = (uint16_t)(b >> 16);
    uint16_t bl = (uint16_t)(b & 0xFFFFu);
    uint32_t ll = dr_mul_u16_u16(al, bl);
    /* ah, bh < 2^15: the two middle products are < 2^31 each, their sum does not carry out of 32 bits. */
    uint32_t mid = dr_mul_u16_u16(al, bh) + dr_mul_u16_u16(ah, bl);
    uint32_t lo = ll + (mid << 16);
    /* a * b = hi * 2^32 + lo, hi < 2^30 */
    uint32_t hi = dr_mul_u16_u16(ah, bh) + (mid >> 16) + ((lo < ll) ? 1u : 0u);
    uint32_t q = (hi << 2) | (lo >> 30);
    uint32_t rem = lo & 0x3FFFFFFFu; /* the discarded 30 bits; a half is 2^29 */
    if (rem > 0x20000000u || (rem == 0x20000000u && (q & 1u) != 0u)) {
        ++q;
    }
    return q;
}
#endif

#if !defined(DR_MUL_U16_ASM)
/* |a| * |x| as (returned value) * 2^16 + *lo16, for am = |a| <= 2^30 and xm = |x| <= 2^16: two 16 x 16 products
 * (xm = 2^16, the sum of two readings at -2^15, is a word move). */
static uint32_t dr_mul_u31_u17(uint32_t am, uint32_t xm, uint16_t DR_RAM *lo16)
{
    uint32_t lo;
    if ((uint16_t)(xm >> 16) != 0u) {
        *lo16 = 0u;
        return am;
    }
    lo = dr_mul_u16_u16((uint16_t)(am & 0xFFFFu), (uint16_t)xm);
    *lo16 = (uint16_t)(lo & 0xFFFFu);
    return dr_mul_u16_u16((uint16_t)(am >> 16), (uint16_t)xm) + (lo >> 16);
}

/* The sum of the two products' magnitudes (each <= 2^46) or their difference, as hi * 2^16 + lo, then its sign
 * (the assembly twin keeps the sum in 48-bit two's complement: hence |a x + b y| < 2^47). */
int32_t dr_dot2_shr17_round(int32_t a, int32_t x, int32_t b, int32_t y)
{
    uint16_t l1;
    uint16_t l2;
    uint16_t lo;
    uint32_t h1 = dr_mul_u31_u17(dr_u32_abs_inl(a), dr_u32_abs_inl(x), &l1);
    uint32_t h2 = dr_mul_u31_u17(dr_u32_abs_inl(b), dr_u32_abs_inl(y), &l2);
    uint32_t hi;
    uint32_t q;
    uint8_t neg1 = (uint8_t)((a < 0) != (x < 0));
    uint8_t neg = (uint8_t)((b < 0) != (y < 0));
    if (neg1 == neg) {
        lo = (uint16_t)(l1 + l2);
        hi = h1 + h2 + ((lo < l1) ? 1u : 0u);
    } else if (h1 > h2 || (h1 == h2 && l1 >= l2)) {
        lo = (uint16_t)(l1 - l2);
        hi = h1 - h2 - ((l1 < l2) ? 1u : 0u);
        neg = neg1;
    } else {
        lo = (uint16_t)(l2 - l1);
        hi = h2 - h1 - ((l2 < l1) ? 1u : 0u);
    }
    /* |sum| / 2^17: the bit below the cut is hi's bit 0, the bits under it lo */
    q = hi >> 1;
    if ((hi & 1u) != 0u && (lo != 0u || (q & 1u) != 0u)) {
        ++q;
    }
    return neg ? (int32_t)(0u - q) : (int32_t)q;
}
#endif

uint32_t dr_mul_u32_u16_shr16(uint32_t a, uint16_t b)
{
    uint32_t hi = dr_mul_u16_u16((uint16_t)(a >> 16), b);
    uint32_t lo = dr_mul_u16_u16((uint16_t)(a & 0xFFFFu), b);
    return hi + (lo >> 16);
}

/* The public forms of dr_fixed_inline.h's functions. */
int32_t dr_s32_asr(int32_t x, uint8_t shift)
{
    return dr_s32_asr_inl(x, shift);
}

uint32_t dr_u32_abs(int32_t x)
{
    return dr_u32_abs_inl(x);
}
