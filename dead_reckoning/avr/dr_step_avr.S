/* SPDX-License-Identifier: MIT */
/* dr_step_avr.S: dr_step() for 8-bit AVR cores with MUL (avr-gcc ABI), built only when DR_STEP_ASM is set.
 *
 * It is the fast step of dead_reckoning.c written by hand: the same arithmetic, so it gives the same bits as the C
 * code (two places use an equivalent form: x_r = x_l's rotation is the exact 56-bit product, tested against pi/16
 * after the rounding, where C tests its top word first; Q24 -> Q16 is the branch-free rounding) (tests/avr compares the two on every step, and with the host build). It
 * takes the common case only: readings -255..256, |S_x| + |S_y| <= 255, |dtheta| < pi/16, x_r = x_l or a
 * small c^2 from dr_hyp_mant_q30 (|x_r - x_l| <= 7, |y_r - y_l| <= 63), and a position whose top byte is not
 * 0x7F or 0x80. Any other step it hands to the portable C dr_step (named dr_step_c in this build) by a jump
 * with the arguments as they came, having written nothing. Eq. numbers as in dead_reckoning.c; docs/avr.md.
 *
 * Why: avr-gcc -Os keeps each 32-bit intermediate in four registers, calls a helper for every 16 x 16 product
 * and turns shifts into loops; this file does the step's 16 x 8 and 16 x 16 products inline and carries only
 * the bytes each value needs (docs/benchmarks.md, "AVR cycles per pose update").
 *
 * Tables: dr_sin_q24, dr_hyp_mant_q30 and dr_hyp_exp are read from data memory, where avr-gcc places `const`
 * objects (they are not PROGMEM).
 *
 * avr-gcc ABI: arguments in r25:r24 (cfg), r23:r22 (pose), r21:r20 (left), r19:r18 (right), r17:r16 (report);
 * result in r24; r2-r17 and r28-r29 are saved by the callee; r1 is zero on entry and on exit. */
#include "dr_step_avr.h" /* dead_reckoning/, on the include path */

#if !defined(__AVR_HAVE_MUL__) || !defined(__AVR_HAVE_JMP_CALL__)
#error "dr_step_avr.S needs an AVR core with MUL and JMP (ATmega): build this MCU without DR_STEP_ASM"
#endif

/* The registers dr_step saves on entry (r2-r15, r28-r29: callee-saved in the avr-gcc ABI), restored on both exits. */
.macro RESTORE_SAVED
    pop  r29
    pop  r28
    pop  r15
    pop  r14
    pop  r13
    pop  r12
    pop  r11
    pop  r10
    pop  r9
    pop  r8
    pop  r7
    pop  r6
    pop  r5
    pop  r4
    pop  r3
    pop  r2
.endm

/* Blocks used twice (for sin and cos, for x and y), as macros: the same instructions as written out. r9 = 0. */

/* (t + 1) >> 1 for t = t3 t2 t1 t0 <= 2^24 + 1: the result, <= 2^23, in t2 t1 t0. */
.macro HALVE_UP t0, t1, t2, t3
    lsr  \t3
    ror  \t2
    ror  \t1
    ror  \t0
    adc  \t0, r9
    adc  \t1, r9
    adc  \t2, r9
.endm

/* dr_gain_q23: k t = (t - corr + 1) >> 1 for t = t3 t2 t1 t0 (Q24, <= 2^24) -> t2 t1 t0 (Q23), corr = ((t16 omk +
 * omk / 2) >> 16, + 1) >> 1, t16 = t's top 16 bits of 24 (0xFFFF for t = 2^24). omk in r15:r14, omk / 2 in
 * r13:r12; uses r24, r27 (t16), r7 r6 r11 r10 (t16 omk). */
.macro GAIN t0, t1, t2, t3
    mov  r24, \t1
    mov  r27, \t2
    tst  \t3
    breq 1f
    ldi  r24, 0xFF
    ldi  r27, 0xFF
1:  mul  r27, r15
    movw r6, r0
    mul  r24, r14
    movw r10, r0
    mul  r24, r15
    add  r11, r0
    adc  r6, r1
    adc  r7, r9
    mul  r27, r14
    add  r11, r0
    adc  r6, r1
    adc  r7, r9
    add  r10, r12                      /* + omk / 2 */
    adc  r11, r13
    adc  r6, r9
    adc  r7, r9
    lsr  r7                            /* corr = (hi16 + 1) >> 1 */
    ror  r6
    adc  r6, r9
    adc  r7, r9
    sub  \t0, r6                       /* (t - corr + 1) >> 1 */
    sbc  \t1, r7
    sbc  \t2, r9
    sbc  \t3, r9
    HALVE_UP \t0, \t1, \t2, \t3
.endm

/* r31 r30 r27 r26 = k2 k1 k0 (24 bits) * m (a byte), then added to a3 a2 a1 a0 when bit 7 of sgn is clear and
 * subtracted when it is set (op = add), or the other way round (op = sub). */
.macro PRODUCT_INTO op, k0, k1, k2, m, sgn, a0, a1, a2, a3
    mul  \k0, \m
    movw r26, r0
    mul  \k2, \m
    movw r30, r0
    mul  \k1, \m
    add  r27, r0
    adc  r30, r1
    adc  r31, r9
    sbrc \sgn, 7
    rjmp 1f
.ifc \op, add
    add  \a0, r26
    adc  \a1, r27
    adc  \a2, r30
    adc  \a3, r31
.else
    sub  \a0, r26
    sbc  \a1, r27
    sbc  \a2, r30
    sbc  \a3, r31
.endif
    rjmp 2f
1:
.ifc \op, add
    sub  \a0, r26
    sbc  \a1, r27
    sbc  \a2, r30
    sbc  \a3, r31
.else
    add  \a0, r26
    adc  \a1, r27
    adc  \a2, r30
    adc  \a3, r31
.endif
2:
.endm

/* dr_shr_round8 of a3 a2 a1 a0 (Q24): + 0x7F + bit 8 carries out exactly for the values to round up; d_q16 =
 * sgn a3 a2 a1 (sgn: the sign byte, a high register; tmp: a high register). Then the position at Y + frac / Y +
 * counts += d_q16 / 2^16, a 48-bit add of d_q16 sign-extended. */
.macro ROUND8_ADD_TO_POS a0, a1, a2, a3, sgn, tmp, frac, counts
    mov  \sgn, \a3
    lsl  \sgn
    sbc  \sgn, \sgn
    ldi  \tmp, 0x7F
    mov  r0, \a1
    lsr  r0
    adc  \tmp, \a0
    adc  \a1, r9
    adc  \a2, r9
    adc  \a3, r9
    adc  \sgn, r9
    ldd  r0, Y + \frac
    add  r0, \a1
    std  Y + \frac, r0
    ldd  r0, Y + \frac + 1
    adc  r0, \a2
    std  Y + \frac + 1, r0
    ldd  r0, Y + \counts
    adc  r0, \a3
    std  Y + \counts, r0
    ldd  r0, Y + \counts + 1
    adc  r0, \sgn
    std  Y + \counts + 1, r0
    ldd  r0, Y + \counts + 2
    adc  r0, \sgn
    std  Y + \counts + 2, r0
    ldd  r0, Y + \counts + 3
    adc  r0, \sgn
    std  Y + \counts + 3, r0
.endm

/* dr_shr_round2 of d_q16 = a3 a2 a1 a0 (+ 1 + bit 2, then >> 2, arithmetic), stored at Z + at. r24 = 1. */
.macro ROUND2_STORE a0, a1, a2, a3, at
    clc
    sbrc \a0, 2
    sec
    adc  \a0, r24
    adc  \a1, r9
    adc  \a2, r9
    adc  \a3, r9
    asr  \a3
    ror  \a2
    ror  \a1
    ror  \a0
    asr  \a3
    ror  \a2
    ror  \a1
    ror  \a0
    std  Z + \at, \a0
    std  Z + \at + 1, \a1
    std  Z + \at + 2, \a2
    std  Z + \at + 3, \a3
.endm

    .section .text.dr_step, "ax", @progbits
    .global dr_step
    .type dr_step, @function

/* Phase 1 (until the step is known to be taken) must leave r16-r25 as they came: the hand-over jumps to
 * dr_step_c with them. Registers of phase 1:
 *   Y    cfg                      r3:r2  S_x, then r2 = |S_x|, r3 = its sign byte (0x00 / 0xFF)
 *   r7:r6  D_x = x_r - x_l        r5:r4  S_y, then r4 = |S_y|, r5 = its sign byte
 *   r9:r8  D_y = y_r - y_l        T      D_y < 0 (the sign of dtheta), kept to Eq. 18
 *   r27:r26  a = |D_y|            r11:r10  mag's low 16 bits, r15:r12 its top 32 (|dtheta| = r15..r12 + r11:r10 / 2^16) */
dr_step:
    push r2
    push r3
    push r4
    push r5
    push r6
    push r7
    push r8
    push r9
    push r10
    push r11
    push r12
    push r13
    push r14
    push r15
    push r28
    push r29
    movw r28, r24                      /* Y = cfg */
    /* Eqs. 1-2: the readings (x_l, y_l), (x_r, y_r) */
    movw r30, r20
    ld   r2, Z                         /* r3:r2 = x_l */
    ldd  r3, Z + 1
    ldd  r4, Z + DR_AVR_MOUSE_DY       /* r5:r4 = y_l */
    ldd  r5, Z + DR_AVR_MOUSE_DY + 1
    movw r30, r18
    ld   r6, Z                         /* r7:r6 = x_r */
    ldd  r7, Z + 1
    ldd  r8, Z + DR_AVR_MOUSE_DY       /* r9:r8 = y_r */
    ldd  r9, Z + DR_AVR_MOUSE_DY + 1
    /* Each reading + 255 in [0, 511] (-255..256): the OR of the four sums' high bytes is 0 or 1. */
    movw r26, r2
    subi r26, lo8(-DR_AVR_FAST_READING_MAX)
    sbci r27, hi8(-DR_AVR_FAST_READING_MAX)
    mov  r31, r27
    movw r26, r4
    subi r26, lo8(-DR_AVR_FAST_READING_MAX)
    sbci r27, hi8(-DR_AVR_FAST_READING_MAX)
    or   r31, r27
    movw r26, r6
    subi r26, lo8(-DR_AVR_FAST_READING_MAX)
    sbci r27, hi8(-DR_AVR_FAST_READING_MAX)
    or   r31, r27
    movw r26, r8
    subi r26, lo8(-DR_AVR_FAST_READING_MAX)
    sbci r27, hi8(-DR_AVR_FAST_READING_MAX)
    or   r31, r27
    andi r31, 0xFE
    breq 1f
    rjmp .Lhand_over
1:
    /* Differences (Eqs. 5-6) and sums S = 2 m (Eqs. 16-17), 16 bits: readings -255..256 */
    sub  r6, r2                        /* D_x = x_r - x_l */
    sbc  r7, r3
    sub  r8, r4                        /* D_y = y_r - y_l */
    sbc  r9, r5
    lsl  r2                            /* S_x = 2 x_l + D_x = x_l + x_r */
    rol  r3
    add  r2, r6
    adc  r3, r7
    lsl  r4                            /* S_y = 2 y_l + D_y */
    rol  r5
    add  r4, r8
    adc  r5, r9
    /* |S_x| + |S_y| <= 255; then |S_x| and |S_y| are bytes and the high bytes of S_x, S_y their signs */
    movw r26, r2
    sbrs r27, 7
    rjmp 2f
    com  r27
    neg  r26
    sbci r27, 0xFF
2:  movw r30, r4
    sbrs r31, 7
    rjmp 3f
    com  r31
    neg  r30
    sbci r31, 0xFF
3:  mov  r2, r26                       /* |S_x| */
    mov  r4, r30                       /* |S_y| */
    add  r26, r30
    adc  r27, r31
    breq 4f                            /* high byte of the sum 0: <= 255 */
    rjmp .Lhand_over
4:  /* the top byte of x and y must not be 0x7F or 0x80 (the C step's saturating path starts there) */
    movw r30, r22
    ldd  r26, Z + DR_AVR_POSE_X_COUNTS + 3
    subi r26, 0x7F
    cpi  r26, 2
    brsh 5f
    rjmp .Lhand_over
5:  ldd  r26, Z + DR_AVR_POSE_Y_COUNTS + 3
    subi r26, 0x7F
    cpi  r26, 2
    brsh 6f
    rjmp .Lhand_over
6:  /* Eqs. 3-6 (continuous form): |dtheta| = |reading difference| * 2^48 / (2 pi D), sign of y_r - y_l */
    bst  r9, 7                         /* T = D_y < 0 */
    movw r26, r8                       /* a = |D_y| <= 511 */
    brtc 8f
    com  r27
    neg  r26
    sbci r27, 0xFF
8:  clr  r10                           /* mag = 0 (a = 0: no rotation) */
    clr  r11
    clr  r12
    clr  r13
    clr  r14
    clr  r15
    mov  r0, r26
    or   r0, r27
    brne 9f
    rjmp .Lround
9:  mov  r0, r6
    or   r0, r7
    breq .Lrot_product
    rjmp .Lrot_root

.Lrot_product:
    /* x_r = x_l: mag = a * rot48 exactly (a <= 511: its low byte times the six bytes, plus rot48 << 8 when
     * a >= 256), seven bytes r10 r11 r12 r13 r14 r15 r8 */
    ldd  r0, Y + DR_AVR_CFG_ROT48
    mul  r26, r0
    movw r10, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 2
    mul  r26, r0
    movw r12, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 4
    mul  r26, r0
    movw r14, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 1
    mul  r26, r0
    add  r11, r0
    adc  r12, r1
    clr  r1
    adc  r13, r1                       /* a high byte of a product <= 0xFE: no further carry */
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 3
    mul  r26, r0
    add  r13, r0
    adc  r14, r1
    clr  r1
    adc  r15, r1
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 5
    mul  r26, r0
    add  r15, r0
    mov  r8, r1
    clr  r1
    adc  r8, r1
    sbrs r27, 0
    rjmp 1f
    ldd  r0, Y + DR_AVR_CFG_ROT48      /* a >= 256: + rot48 << 8 */
    add  r11, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 1
    adc  r12, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 2
    adc  r13, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 3
    adc  r14, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 4
    adc  r15, r0
    ldd  r0, Y + DR_AVR_CFG_ROT48 + 5
    adc  r8, r0
1:  tst  r8                            /* mag >= 2^48 units: far above pi/16 */
    breq 2f
    rjmp .Lhand_over
2:  rjmp .Lround

.Lrot_root:
    /* Eq. 5 with x_r != x_l: c^2 = D_x^2 + D_y^2 from the exact table of small roots (dr_eq6_sqrt_fast) */
    sbrs r7, 7                         /* b = |D_x| -> r7:r6 (r1 = 0 here) */
    rjmp 1f
    neg  r7
    neg  r6
    sbc  r7, r1
1:  tst  r27                           /* a <= 63 */
    brne 2f
    cpi  r26, DR_AVR_HYP_A_MAX + 1
    brsh 2f
    tst  r7                            /* b <= 7 */
    brne 2f
    mov  r30, r6
    cpi  r30, DR_AVR_HYP_B_MAX + 1
    brlo 3f
2:  rjmp .Lhand_over
3:  /* k = (b - 1) * 64 + a -> r31:r30; n = dr_hyp_exp[k] (pushed), Z = &dr_hyp_mant_q30[k] */
    dec  r30
    mov  r31, r30
    clr  r30
    lsr  r31
    ror  r30
    lsr  r31
    ror  r30
    or   r30, r26
    movw r26, r30
    subi r30, lo8(-(dr_hyp_exp))
    sbci r31, hi8(-(dr_hyp_exp))
    ld   r0, Z
    push r0
    movw r30, r26
    lsl  r30
    rol  r31
    lsl  r30
    rol  r31
    subi r30, lo8(-(dr_hyp_mant_q30))
    sbci r31, hi8(-(dr_hyp_mant_q30))
    /* p = dr_mul_u32_u32_top32(m, rot_mant): W = sum of m_i R_j 2^(8 (i + j - 2)) over the byte pairs with
     * i >= 2 or j >= 2, plus 0xC000; p = W >> 16. W: r10 .. r15. R = rot_mant: r6 r7 r8 r9; m2, m3: r26, r27;
     * m0, m1 read when used. Products are added in order of position, so the carry out of W[p + 1] lands in
     * W[p + 2], which holds only carries so far and cannot overflow. */
    ldi  r26, 0xC0
    clr  r10
    mov  r11, r26
    clr  r12
    clr  r13
    clr  r14
    clr  r15
    ldd  r6, Y + DR_AVR_CFG_ROT_MANT
    ldd  r7, Y + DR_AVR_CFG_ROT_MANT + 1
    ldd  r8, Y + DR_AVR_CFG_ROT_MANT + 2
    ldd  r9, Y + DR_AVR_CFG_ROT_MANT + 3
    ldd  r26, Z + 2
    ldd  r27, Z + 3
    /* position 0: m2 R0, m0 R2 */
    mul  r26, r6
    add  r10, r0
    adc  r11, r1
    clr  r1
    adc  r12, r1
    ldd  r0, Z + 0
    mul  r0, r8
    add  r10, r0
    adc  r11, r1
    clr  r1
    adc  r12, r1
    /* position 1: m3 R0, m2 R1, m1 R2, m0 R3 */
    mul  r27, r6
    add  r11, r0
    adc  r12, r1
    clr  r1
    adc  r13, r1
    mul  r26, r7
    add  r11, r0
    adc  r12, r1
    clr  r1
    adc  r13, r1
    ldd  r0, Z + 1
    mul  r0, r8
    add  r11, r0
    adc  r12, r1
    clr  r1
    adc  r13, r1
    ldd  r0, Z + 0
    mul  r0, r9
    add  r11, r0
    adc  r12, r1
    clr  r1
    adc  r13, r1
    /* position 2: m3 R1, m2 R2, m1 R3 */
    mul  r27, r7
    add  r12, r0
    adc  r13, r1
    clr  r1
    adc  r14, r1
    mul  r26, r8
    add  r12, r0
    adc  r13, r1
    clr  r1
    adc  r14, r1
    ldd  r0, Z + 1
    mul  r0, r9
    add  r12, r0
    adc  r13, r1
    clr  r1
    adc  r14, r1
    /* position 3: m3 R2, m2 R3 */
    mul  r27, r8
    add  r13, r0
    adc  r14, r1
    clr  r1
    adc  r15, r1
    mul  r26, r9
    add  r13, r0
    adc  r14, r1
    clr  r1
    adc  r15, r1
    /* position 4: m3 R3 */
    mul  r27, r9
    add  r14, r0
    adc  r15, r1
    clr  r1
    /* |dtheta| = p * 2^s units of 2^-48 turn, s = 30 - rot_shift - n; s >= 16 is far above pi/16 */
    pop  r0
    ldi  r26, 30
    ldd  r27, Y + DR_AVR_CFG_ROT_SHIFT
    sub  r26, r27
    sub  r26, r0
    cpi  r26, 16
    brlo 4f
    rjmp .Lhand_over
4:  /* mag = p << s = (p << 16) >> (16 - s): p is in r15..r12, the shift brings its low bits into r11:r10 */
    ldi  r27, 16
    sub  r27, r26                      /* 16 - s = 1..16 */
    clr  r10
    clr  r11
    cpi  r27, 8
    brlo 5f
    mov  r10, r11
    mov  r11, r12
    mov  r12, r13
    mov  r13, r14
    mov  r14, r15
    clr  r15
    subi r27, 8
    breq .Lround
5:  lsr  r15
    ror  r14
    ror  r13
    ror  r12
    ror  r11
    ror  r10
    dec  r27
    brne 5b

.Lround:
    /* dabs = mag rounded to whole units, ties to even (dr_round_frac16) -> r31 r30 r27 r26 */
    movw r26, r12
    movw r30, r14
    sbrs r11, 7                        /* fraction < 0x8000: down */
    rjmp 2f
    tst  r10                           /* > 0x8000: up */
    brne 1f
    mov  r0, r11
    lsl  r0
    brne 1f
    sbrs r12, 0                        /* exactly 0x8000: up when odd */
    rjmp 2f
1:  subi r26, 0xFF
    sbci r27, 0xFF
    sbci r30, 0xFF
    sbci r31, 0xFF
2:  cpi  r31, hi8(DR_AVR_FAST_DTHETA_MAX >> 16) /* |dtheta| < pi/16, after the rounding */
    brlo .Ltaken
    /* fall through */

.Lhand_over:
    /* The C step takes it: the registers as they came (r16-r25 were not written), r1 = 0. */
    clr  r1
    RESTORE_SAVED
    jmp  dr_step_c

/* Phase 2: the step is taken; r18-r27, r30, r31 are free but Y (pose) and r17:r16 (report). */
.Ltaken:
    movw r24, r30                      /* dabs = r25 r24 r27 r26 */
    /* report->residual_x_counts = x_r - x_l, read again (D_x is gone on the root path): nothing is written before
     * the step is known to be taken, so a report that shares memory with the readings hands over as in C */
    movw r30, r16
    sbiw r30, 0
    breq 1f
    movw r28, r20                      /* Y = left */
    ld   r8, Y
    ldd  r9, Y + 1
    movw r28, r18                      /* Y = right */
    ld   r0, Y
    sub  r0, r8
    std  Z + DR_AVR_REPORT_RESIDUAL, r0
    ldd  r0, Y + 1
    sbc  r0, r9
    std  Z + DR_AVR_REPORT_RESIDUAL + 1, r0
    lsl  r0
    sbc  r0, r0
    std  Z + DR_AVR_REPORT_RESIDUAL + 2, r0
    std  Z + DR_AVR_REPORT_RESIDUAL + 3, r0
1:  movw r28, r22                      /* Y = pose */
    /* q = |dtheta| >> 11 (bits 11-26, dabs < 2^27) -> r7:r6, for 1 - k */
    mov  r6, r27
    mov  r7, r24
    mov  r0, r25
    lsr  r0
    ror  r7
    ror  r6
    lsr  r0
    ror  r7
    ror  r6
    lsr  r0
    ror  r7
    ror  r6
    /* dtheta = -dabs when y_r < y_l */
    brtc 1f
    com  r25
    com  r24
    com  r27
    neg  r26
    sbci r27, 0xFF
    sbci r24, 0xFF
    sbci r25, 0xFF
1:  movw r30, r16
    sbiw r30, 0
    breq 2f
    std  Z + DR_AVR_REPORT_DTHETA, r26
    std  Z + DR_AVR_REPORT_DTHETA + 1, r27
    std  Z + DR_AVR_REPORT_DTHETA + 2, r24
    std  Z + DR_AVR_REPORT_DTHETA + 3, r25
2:  /* Eq. 18 and psi = theta + dtheta / 2 (Eqs. 16-17): heading r21 r20 r19 r18, fraction r23:r22 */
    ldd  r18, Y + DR_AVR_POSE_HEADING
    ldd  r19, Y + DR_AVR_POSE_HEADING + 1
    ldd  r20, Y + DR_AVR_POSE_HEADING + 2
    ldd  r21, Y + DR_AVR_POSE_HEADING + 3
    ldd  r22, Y + DR_AVR_POSE_HEADING_FRAC
    ldd  r23, Y + DR_AVR_POSE_HEADING_FRAC + 1
    asr  r25                           /* psi = heading + (dtheta >> 1) + (fraction >= 0x8000) */
    ror  r24
    ror  r27
    ror  r26
    mov  r0, r23
    lsl  r0
    adc  r26, r18
    adc  r27, r19
    adc  r24, r20
    adc  r25, r21
    brts 3f                            /* heading (48 bits) += mag, or -= for dtheta < 0: wraps by itself */
    add  r22, r10
    adc  r23, r11
    adc  r18, r12
    adc  r19, r13
    adc  r20, r14
    adc  r21, r15
    rjmp 4f
3:  sub  r22, r10
    sbc  r23, r11
    sbc  r18, r12
    sbc  r19, r13
    sbc  r20, r14
    sbc  r21, r15
4:  std  Y + DR_AVR_POSE_HEADING, r18
    std  Y + DR_AVR_POSE_HEADING + 1, r19
    std  Y + DR_AVR_POSE_HEADING + 2, r20
    std  Y + DR_AVR_POSE_HEADING + 3, r21
    std  Y + DR_AVR_POSE_HEADING_FRAC, r22
    std  Y + DR_AVR_POSE_HEADING_FRAC + 1, r23
    /* psi + 16 (rounded to 2^-27 turn): quadrant = bits 31-30, index i = bits 29-21, fraction f = bits 20-5 */
    subi r26, 0xF0
    sbci r27, 0xFF
    sbci r24, 0xFF
    sbci r25, 0xFF
    mov  r13, r25
    lsl  r26
    rol  r27
    rol  r24
    rol  r25
    lsl  r26
    rol  r27
    rol  r24
    rol  r25
    lsl  r26
    rol  r27
    rol  r24
    rol  r25                           /* i = C:r25, f = r24:r27 */
    clr  r31
    rol  r31
    mov  r30, r25
    lsl  r30                           /* 4 i -> r19:r18 */
    rol  r31
    lsl  r30
    rol  r31
    movw r18, r30
    subi r30, lo8(-(dr_sin_q24))
    sbci r31, hi8(-(dr_sin_q24))
    /* The quadrant's turn applied to S (exact; the products below take |S| and a sign byte): bit 30 turns S
     * by pi/2, (x, y) -> (-y, x); bit 31 by pi. */
    sbrs r13, 6
    rjmp 5f
    mov  r0, r2
    mov  r2, r4
    mov  r4, r0
    mov  r0, r3
    mov  r3, r5
    com  r3
    mov  r5, r0
5:  sbrs r13, 7
    rjmp 6f
    com  r3
    com  r5
6:  clr  r9                            /* r9 = 0 from here on */
    /* Eqs. 16-17: s = sin within the quadrant, Q24: ps[0] + ((ps[1] - ps[0]) f + 0x8000) >> 16 -> r23..r20 */
    ld   r20, Z
    ldd  r21, Z + 1
    ldd  r22, Z + 2                    /* ps[0] < 2^24 (i <= 511) */
    clr  r23
    ldd  r10, Z + 4
    ldd  r11, Z + 5
    sub  r10, r20                      /* d = (ps[1] - ps[0]) mod 2^16 */
    sbc  r11, r21
    mul  r11, r24
    movw r14, r0
    mul  r10, r27
    mov  r12, r1
    mul  r10, r24
    add  r12, r0
    adc  r14, r1
    adc  r15, r9
    mul  r11, r27
    add  r12, r0
    adc  r14, r1
    adc  r15, r9
    lsl  r12                           /* + 0x8000: carry from bit 15 */
    adc  r14, r9
    adc  r15, r9
    add  r20, r14
    adc  r21, r15
    adc  r22, r9
    adc  r23, r9
    /* c = cos within the quadrant, Q24: the sine of the complement from the far end of the same interval,
     * pc = &dr_sin_q24[511 - i]: pc[1] - ((pc[1] - pc[0]) f + 0x8000) >> 16 -> r26 r25 r19 r18 */
    ldi  r30, lo8(dr_sin_q24 + 4 * DR_AVR_SIN_LAST_INTERVAL)
    ldi  r31, hi8(dr_sin_q24 + 4 * DR_AVR_SIN_LAST_INTERVAL)
    sub  r30, r18
    sbc  r31, r19
    ldd  r18, Z + 4
    ldd  r19, Z + 5
    ldd  r25, Z + 6
    ldd  r26, Z + 7                    /* pc[1] <= 2^24 */
    ld   r10, Z
    ldd  r11, Z + 1
    mov  r14, r18
    mov  r15, r19
    sub  r14, r10                      /* d = (pc[1] - pc[0]) mod 2^16 */
    sbc  r15, r11
    mul  r15, r24
    movw r10, r0
    mul  r14, r27
    mov  r12, r1
    mul  r14, r24
    add  r12, r0
    adc  r10, r1
    adc  r11, r9
    mul  r15, r27
    add  r12, r0
    adc  r10, r1
    adc  r11, r9
    lsl  r12
    adc  r10, r9
    adc  r11, r9
    sub  r18, r10
    sbc  r19, r11
    sbc  r25, r9
    sbc  r26, r9
    /* Eqs. 7-15: 1 - k in Q25 from q (dr_chord_deficit_q25) -> r15:r14. q2h = q^2 >> 16 -> r11:r10 */
    mul  r7, r7
    movw r10, r0
    mul  r6, r6
    mov  r12, r1
    mul  r6, r7
    add  r12, r0
    adc  r10, r1
    adc  r11, r9
    add  r12, r0
    adc  r10, r1
    adc  r11, r9
    clr  r1
    clr  r14
    clr  r15
    mov  r0, r10
    or   r0, r11
    brne 7f
    rjmp .Lgain_one                    /* q2h = 0: 1 - k = 0 */
7:  ldi  r24, lo8(DR_AVR_OMK_C1)        /* c = C1 - (q2h >= C4_FROM ? (q2h C2) >> 16 : 0) -> r27:r24 */
    ldi  r27, hi8(DR_AVR_OMK_C1)
    ldi  r30, lo8(DR_AVR_OMK_C4_FROM)
    ldi  r31, hi8(DR_AVR_OMK_C4_FROM)
    cp   r10, r30
    cpc  r11, r31
    brlo 8f
    ldi  r30, DR_AVR_OMK_C2
    mul  r10, r30
    mov  r12, r1
    mul  r11, r30
    add  r12, r0
    adc  r1, r9
    sub  r24, r1
    sbc  r27, r9
8:  mul  r11, r27                      /* omk = (q2h c + 0x8000) >> 16 */
    movw r14, r0
    mul  r10, r24
    mov  r12, r1
    mul  r10, r27
    add  r12, r0
    adc  r14, r1
    adc  r15, r9
    mul  r11, r24
    add  r12, r0
    adc  r14, r1
    adc  r15, r9
    lsl  r12
    adc  r14, r9
    adc  r15, r9
    /* k t = (t - corr + 1) >> 1, corr = ((t16 omk + omk / 2) >> 16, + 1) >> 1, t16 = t's top 16 bits of 24
     * (0xFFFF for t = 2^24) (dr_gain_q23). omk / 2 -> r13:r12. */
    movw r12, r14
    lsr  r13
    ror  r12
    GAIN r20, r21, r22, r23            /* ks from s (r23..r20) -> r22 r21 r20 */
    GAIN r18, r19, r25, r26            /* kc from c (r26 r25 r19 r18) -> r25 r19 r18 */
    rjmp .Lrotate

.Lgain_one:
    /* 1 - k = 0: k t = (t + 1) >> 1 */
    HALVE_UP r20, r21, r22, r23
    HALVE_UP r18, r19, r25, r26

.Lrotate:
    /* Eqs. 16-17 within the quadrant, Q24 (ks, kc in Q23 times S = 2 m): dx = kc S_x - ks S_y -> r13..r10,
     * dy = ks S_x + kc S_y -> r7 r6 r15 r14; |S_x|, |S_y| <= 255 bytes, so each product is 24 x 8 bits
     * into r31 r30 r27 r26. The true dx, dy fit int32 (|.| <= 255 * 2^23). */
    clr  r1
    clr  r10
    clr  r11
    clr  r12
    clr  r13
    clr  r14
    clr  r15
    clr  r6
    clr  r7
    PRODUCT_INTO add, r18, r19, r25, r2, r3, r10, r11, r12, r13   /* dx += kc S_x */
    PRODUCT_INTO sub, r20, r21, r22, r4, r5, r10, r11, r12, r13   /* dx -= ks S_y */
    PRODUCT_INTO add, r20, r21, r22, r2, r3, r14, r15, r6, r7     /* dy += ks S_x */
    PRODUCT_INTO add, r18, r19, r25, r4, r5, r14, r15, r6, r7     /* dy += kc S_y */
    clr  r1
    /* Q24 -> Q16, to nearest, ties to even, into the position: dx_q16 = r26 r13 r12 r11, dy_q16 = r27 r7 r6 r15 */
    ROUND8_ADD_TO_POS r10, r11, r12, r13, r26, r27, DR_AVR_POSE_X_FRAC, DR_AVR_POSE_X_COUNTS
    ROUND8_ADD_TO_POS r14, r15, r6, r7, r27, r24, DR_AVR_POSE_Y_FRAC, DR_AVR_POSE_Y_COUNTS
    /* report: dx, dy in Q14 (dr_shr_round2: + 1 + bit 2, then >> 2), status OK */
    movw r30, r16
    sbiw r30, 0
    breq .Ldone
    ldi  r24, 1
    ROUND2_STORE r11, r12, r13, r26, DR_AVR_REPORT_DX
    ROUND2_STORE r15, r6, r7, r27, DR_AVR_REPORT_DY
    std  Z + DR_AVR_REPORT_STATUS, r9
.Ldone:
    clr  r24                           /* DR_STEP_OK */
    RESTORE_SAVED
    ret
    .size dr_step, . - dr_step
