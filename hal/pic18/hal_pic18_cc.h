/* SPDX-License-Identifier: MIT */
/* hal_pic18_cc.h: the few things the PIC18 C compilers spell differently, so that the HAL, the core and the firmware
 * build unchanged with Microchip XC8 (Makefile.xc8, the product's compiler) and with SDCC's PIC18 port (the free
 * compiler the test suite builds: docs/pic18.md). Nothing outside hal/pic18 includes it, and
 * nothing outside this header is compiler-specific.
 *
 *   HAL_PIC18_ISR_HIGH(name)  defines the high-priority interrupt handler (vector 0x0008)
 *   HAL_PIC18_ISR_LOW(name)   defines the low-priority interrupt handler (vector 0x0018)
 *   HAL_PIC18_CLRWDT()        clears the watchdog (the CLRWDT instruction)
 *   HAL_PIC18_DELAY_MS(ms)    busy-waits ms milliseconds at FW_FOSC_HZ (a constant 1..255)
 *   HAL_PIC18_MUL_U8(a, b)    the uint16_t product of two uint8_t values, on the 8 x 8 hardware multiplier
 *   the SFRs and their bit structs (PORTB, PORTBbits.RB1, ...) with XC8's names
 *
 * XC8: <xc.h> (v2 syntax; the host register-map check compiles this branch against its own xc.h, generated from
 * gputils' p18f87j11.inc). SDCC: pic18_sfr_sdcc.h, generated from the same .inc by
 * tests/pic18_regcheck/gen_pic18_header.cpp --sdcc (Debian's SDCC has no device headers). Configuration words
 * use `#pragma config NAME = VALUE`, which both compilers take. */
#ifndef HAL_PIC18_CC_H
#define HAL_PIC18_CC_H

#include <stdint.h>

#if defined(__SDCC_pic16)

#include "pic18_sfr_sdcc.h"

/* The high-priority vector keeps WREG, STATUS and BSR in the shadow registers and returns with RETFIE FAST (as
 * XC8 does): nothing else uses them, since the low-priority vector saves its own (an interrupt of either priority
 * fills the shadow registers, so only the high one may return with them) and no code calls with CALL FAST. */
#define HAL_PIC18_ISR_HIGH(name) void name(void) __shadowregs __interrupt(1)
#define HAL_PIC18_ISR_LOW(name) void name(void) __interrupt(2)
#define HAL_PIC18_CLRWDT() __asm clrwdt __endasm

/* Busy-waits ms milliseconds: 10,000 instruction cycles per ms at 40 MHz (hal_pic18_board.c). */
void hal_pic18_delay_ms(uint8_t ms);
#define HAL_PIC18_DELAY_MS(ms) hal_pic18_delay_ms((uint8_t)(ms))

/* SDCC emits MULLW / MULWF (one cycle) for a product of two uint8_t operands taken as uint16_t, and a call to its
 * 16 x 16 __mulint (about 100 cycles) for any wider operand, even a zero-extended byte. Its 8 x 8 product is
 * unsigned (checked in the generated code, and by the pic18 tests' bit-exact runs), whatever C's notional
 * promotion to a 16-bit int says. */
#define HAL_PIC18_MUL_U8(a, b) ((uint16_t)((uint8_t)(a) * (uint8_t)(b)))

#else /* XC8 */

#include <xc.h>

#define HAL_PIC18_ISR_HIGH(name) void __interrupt(high_priority) name(void)
#define HAL_PIC18_ISR_LOW(name) void __interrupt(low_priority) name(void)
#define HAL_PIC18_CLRWDT() CLRWDT()
/* XC8's built-in, which needs _XTAL_FREQ (Fosc, not Fosc/4). */
#define HAL_PIC18_DELAY_MS(ms) __delay_ms(ms)
/* In unsigned 16-bit arithmetic (no int overflow); XC8 uses the hardware multiplier for it. */
#define HAL_PIC18_MUL_U8(a, b) ((uint16_t)((uint16_t)(uint8_t)(a) * (uint16_t)(uint8_t)(b)))

#endif

#endif /* HAL_PIC18_CC_H */
