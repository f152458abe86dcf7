/* SPDX-License-Identifier: MIT */
/* dr_fixed.h: integer helpers of the dead-reckoning core, written for a 16-bit int.
 *
 * The per-sample path may use add, multiply, shift and small tables only: no float, no
 * 64-bit integer type (XC8 for PIC18 and the AVR are 8-bit machines) and no division.
 * Wide products are built here from 16 x 16 -> 32 bit multiplies, in a two-word
 * unsigned 64-bit value `dr_u64_t`. Every rounding shift here rounds to nearest with ties
 * to even, so arithmetic error has no preferred sign and does not drift one way. (The table
 * interpolations in dead_reckoning.c round their terms to nearest with ties up, by adding
 * half a unit: a tie there is one fraction value in 2^16 or more.)
 */
#ifndef DR_FIXED_H
#define DR_FIXED_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* DR_RAM qualifies a pointer to RAM. SDCC's PIC18 port makes an unqualified pointer generic: 3 bytes, and every access
 * through it a call into its runtime that first asks which memory it points to (about 30 cycles); __data makes it a
 * 2-byte RAM pointer, read in a few instructions. The core's functions take their objects through DR_RAM pointers, so
 * callers pass the addresses of objects in RAM (not of const objects, which SDCC puts in program memory; the
 * calibration's parameters, read once by dr_cal_init, may be anywhere). Other compilers: nothing. */
#if defined(__SDCC_pic16)
#define DR_RAM __data
#else
#define DR_RAM
#endif

/* DR_ROM qualifies a pointer to program memory (the const tables): SDCC's PIC18 port's __code, read with TBLRD in a few
 * instructions instead of through its generic-pointer calls. Other compilers: nothing. */
#if defined(__SDCC_pic16)
#define DR_ROM __code
#else
#define DR_ROM
#endif

/* DR_INLINE: inline this static function; DR_NOINLINE: keep it out of line. gcc: dr_step's general path and its
 * fast step each get their own small stack frame on 8-bit MCUs instead of one large frame that every access must
 * reach through. SDCC inlines a static inline function, and each call it saves costs tens of cycles on the PIC18
 * (the arguments go through the software stack and the callee saves the registers it uses). Optimisation hints
 * only; other compilers ignore them. */
#if defined(__GNUC__)
#define DR_NOINLINE __attribute__((noinline))
#define DR_INLINE __attribute__((always_inline)) inline
#elif defined(__SDCC)
#define DR_NOINLINE
#define DR_INLINE inline
#else
#define DR_NOINLINE
#define DR_INLINE
#endif

/* A 64-bit two's-complement value held as two 32-bit words: value = hi * 2^32 + lo. */
typedef struct {
    uint32_t hi;
    uint32_t lo;
} dr_u64_t;

/* 16 x 16 -> 32 bit products. Separate functions on purpose: avr-gcc turns an inline 16 x 16 product of
 * widened operands into a full 32 x 32 library multiply (__mulsi3), three times slower than
 * __umulhisi3; behind a call it keeps the 16-bit multiply (docs/benchmarks.md). */
uint32_t dr_mul_u16_u16(uint16_t a, uint16_t b);
/* DR_MUL_U16_ASM = 1: dr_mul_u16_u16, dr_mul_u16_s16 and dr_mul_s16_s16 are assembly primitives (SDCC's PIC18
 * port: dead_reckoning/pic18/dr_mul_pic18.asm, with the hardware multiplier; the C in dr_fixed.c is the reference
 * they are tested against), and the core's inline products call them. */

/* a * b, exact, for signed and mixed 16-bit operands (from dr_mul_u16_u16 and sign corrections). */
int32_t dr_mul_s16_s16(int16_t a, int16_t b);
int32_t dr_mul_u16_s16(uint16_t a, int16_t b);

/* The 64-bit helpers take and give dr_u64_t through pointers only (no struct is passed, returned or assigned by
 * value: SDCC's PIC18 port accepts none of these). An output may be the same object as an input. */

/* *product = a * b, exact (unsigned 32 x 32 -> 64 from four 16 x 16 -> 32 products). */
void dr_mul_u32_u32(uint32_t a, uint32_t b, dr_u64_t DR_RAM *product);

/* *product = a * b, exact, with a signed: the product as a two's-complement 64-bit value. */
void dr_mul_s32_u32(int32_t a, uint32_t b, dr_u64_t DR_RAM *product);

/* *product = a * b, exact, both signed. */
void dr_mul_s32_s32(int32_t a, int32_t b, dr_u64_t DR_RAM *product);

/* *diff = a - b and *sum = a + b on two's-complement 64-bit values (wrap modulo 2^64). */
void dr_u64_sub(const dr_u64_t DR_RAM *a, const dr_u64_t DR_RAM *b, dr_u64_t DR_RAM *diff);
void dr_u64_add(const dr_u64_t DR_RAM *a, const dr_u64_t DR_RAM *b, dr_u64_t DR_RAM *sum);

/* Value of the two's-complement 64-bit v divided by 2^shift (1 <= shift <= 62), rounded to
 * nearest, ties to even, as int32. Returns 0 and sets *overflow = 1 when the rounded
 * result is outside the symmetric range -(2^31 - 1)..2^31 - 1 (-2^31 is refused too: the
 * magnitude is rounded, and its negation always fits; the caller reports a saturation
 * status); *overflow is left alone otherwise. */
int32_t dr_s64_shr_round(const dr_u64_t DR_RAM *v, uint8_t shift, uint8_t DR_RAM *overflow);

/* Unsigned variant: v / 2^shift rounded to nearest, ties to even, as uint32 (0 <= shift <= 63).
 * Sets *overflow = 1 when the result exceeds 0xFFFFFFFF. */
uint32_t dr_u64_shr_round(const dr_u64_t DR_RAM *v, uint8_t shift, uint8_t DR_RAM *overflow);

/* a * b / 2^shift rounded to nearest, ties to even (1 <= shift <= 62): dr_s64_shr_round of the exact product,
 * with its *overflow contract. */
int32_t dr_mul_s32_s32_shr_round(int32_t a, int32_t b, uint8_t shift, uint8_t DR_RAM *overflow);

/* *neg = -v modulo 2^64. */
void dr_u64_neg(const dr_u64_t DR_RAM *v, dr_u64_t DR_RAM *neg);

/* a * b / 2^30 rounded to nearest, ties to even, for a, b < 2^31 (result < 2^32): the product of Q30 values, from
 * four 16 x 16 products. An assembly primitive when DR_MUL_U16_ASM = 1 (the C in dr_fixed.c is its reference). */
uint32_t dr_mul_u31_u31_shr30_round(uint32_t a, uint32_t b);

/* (a x + b y) / 2^17 rounded to nearest, ties to even, exact, for |a|, |b| <= 2^30, |x|, |y| <= 2^16 and
 * |a x + b y| < 2^47 (the result is then below 2^30 in magnitude): a 48-bit sum. An assembly primitive when
 * DR_MUL_U16_ASM = 1. */
int32_t dr_dot2_shr17_round(int32_t a, int32_t x, int32_t b, int32_t y);

/* (a * b) / 2^16, truncated toward zero, exact otherwise: a 32 x 16 -> 48 bit product's top 32 bits
 * for a < 2^32 and b < 2^16 (result < 2^32). Used for table interpolation. */
uint32_t dr_mul_u32_u16_shr16(uint32_t a, uint16_t b);

/* x / 2^shift rounded to nearest, ties to even (signed, 0 <= shift <= 30). Portable: does not rely on
 * the implementation-defined right shift of negative values. */
int32_t dr_s32_shr_round(int32_t x, uint8_t shift);

/* floor(x / 2^shift) for signed x (0 <= shift <= 31): the arithmetic shift (C99 leaves >> of a negative value to the
 * implementation; gcc, clang, avr-gcc, XC8 and SDCC shift arithmetically, and dr_fixed.c fails to compile on a
 * compiler that does not). */
int32_t dr_s32_asr(int32_t x, uint8_t shift);

/* |x| as uint32 (defined for INT32_MIN). */
uint32_t dr_u32_abs(int32_t x);

#ifdef __cplusplus
}
#endif

#endif /* DR_FIXED_H */
