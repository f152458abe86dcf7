/* SPDX-License-Identifier: MIT */
/* fw_timing.h: every clock-derived constant of the firmware, derived in ONE place from Fosc.
 *
 * Sources: hardware.md §2 (PIC18F87J11 at 40 MHz: Timer2/CCP PWM formula, EUSART baud formula,
 * MSSP clock selects). tests/firmware_parts/test_timing.cpp recomputes each one from the datasheet
 * formula and checks it. Plain integer macros so XC8, gcc and g++ all fold them at compile time.
 */
#ifndef FW_TIMING_H
#define FW_TIMING_H

#include <stdint.h>

/* ---- Clock (hardware.md §1/§2): 10 MHz crystal, HSPLL + OSCTUNE.PLLEN = x4. ---- */
#define FW_CRYSTAL_HZ 10000000UL
#define FW_PLL_FACTOR 4UL
#define FW_FOSC_HZ (FW_CRYSTAL_HZ * FW_PLL_FACTOR) /* 40 MHz; XC8's _XTAL_FREQ */
#define FW_FCY_HZ (FW_FOSC_HZ / 4UL)               /* instruction clock, 10 MIPS */

/* ---- PWM on Timer2 (hardware.md §2 "CCP/ECCP"): period = (PR2+1)*4*Tosc*prescale,
 * 10-bit duty D with fraction D / (4*(PR2+1)). Chosen: 10 kHz with 1000 steps, so D = duty_permille
 * exactly and the Timer2 period is an integer number of microseconds (the time base, below). ---- */
#define FW_PWM_FREQ_HZ 10000UL
#define FW_PWM_T2_PRESCALE 4UL /* T2CKPS = 01 */
#define FW_PWM_T2CKPS_BITS 1u  /* T2CON.T2CKPS1:0 for prescale 4 (00 = 1, 01 = 4, 1x = 16) */
#define FW_PWM_PR2 ((FW_FOSC_HZ / (4UL * FW_PWM_T2_PRESCALE * FW_PWM_FREQ_HZ)) - 1UL) /* 249 */
#define FW_PWM_STEPS (4UL * (FW_PWM_PR2 + 1UL))                                       /* 1000 */
#define FW_PWM_DUTY_MAX_PERMILLE 1000u

/* ---- Time base: Timer0, 16-bit, free-running from Fosc/4 with prescale 1:4 (the same 400 ns count as Timer2's),
 * read for the time; the Timer2 interrupt (TMR2IF with postscale 1:10: once per 10 PWM periods = 1 ms) advances a
 * 32-bit microsecond base by one tick, and the base's Timer0 count by exactly the tick's counts (both timers count
 * the same clock). hal_time_us() = base + (TMR0 - its count at the base) * FW_T2_COUNT_NS / 1000. ---- */
#define FW_T2_COUNT_NS ((4UL * FW_PWM_T2_PRESCALE * 1000UL) / (FW_FOSC_HZ / 1000000UL))              /* 400 ns */
#define FW_T2_PERIOD_US (((FW_PWM_PR2 + 1UL) * 4UL * FW_PWM_T2_PRESCALE) / (FW_FOSC_HZ / 1000000UL)) /* 100 */
/* The periodic tick (hal_time_ticks()), and the time base's interrupt: a whole number of Timer2 periods. */
#define FW_TICK_PERIOD_US 1000UL
#define FW_TICK_T2_PERIODS (FW_TICK_PERIOD_US / FW_T2_PERIOD_US) /* 10 */
#define FW_T2_OUTPS_BITS ((uint8_t)(FW_TICK_T2_PERIODS - 1UL))   /* T2OUTPS: 1:10 */
/* Timer0 (hardware.md §2 "Timer0"): T0CON = TMR0ON | 16-bit (T08BIT = 0) | Fosc/4 (T0CS = 0) | prescaler
 * assigned (PSA = 0) | T0PS = 001 (1:4). */
#define FW_T0_PRESCALE 4UL
#define FW_T0CON_BITS 0x81u
#define FW_T0_COUNT_NS ((4UL * FW_T0_PRESCALE * 1000UL) / (FW_FOSC_HZ / 1000000UL)) /* 400 ns */
#define FW_T0_COUNTS_PER_TICK ((FW_TICK_PERIOD_US * 1000UL) / FW_T0_COUNT_NS)       /* 2500 */
/* Timer0 counts -> whole microseconds: hal/pic18/hal_pic18_internal.h (HAL_PIC18_T0_COUNTS_TO_US, exact for every 16-bit
 * count). */

/* ---- EUSART1 (hardware.md §2 "EUSART"): BRG16 = BRGH = 1: baud = Fosc / (4 (n + 1)). ---- */
#define FW_UART_BAUD 115200UL
#define FW_UART_BRG16 1u
#define FW_UART_BRGH 1u
#define FW_UART_BRG (((FW_FOSC_HZ + 2UL * FW_UART_BAUD) / (4UL * FW_UART_BAUD)) - 1UL) /* 86 (rounded) */
#define FW_UART_ACTUAL_BAUD (FW_FOSC_HZ / (4UL * (FW_UART_BRG + 1UL)))                 /* 114942 */
/* One 8N1 frame = 10 bits; the host HAL uses this to model "tx ready". */
#define FW_UART_BYTE_NS ((10UL * 4UL * (FW_UART_BRG + 1UL) * 1000UL) / (FW_FOSC_HZ / 1000000UL)) /* 87000 */

/* ---- MSSP1 SPI to the MCP23S17 (hardware.md §1/§2): SSPM = 0001, Fosc/16 = 2.5 MHz (the
 * expander takes up to 10 MHz; Fosc/4 would sit exactly at that limit). Mode 0,0: CKP = 0, CKE = 1. */
#define FW_SPI_SSPM_BITS 1u
#define FW_SPI_DIVISOR 16UL
#define FW_SPI_CLOCK_HZ (FW_FOSC_HZ / FW_SPI_DIVISOR)                               /* 2.5 MHz */
#define FW_SPI_BYTE_NS ((8UL * FW_SPI_DIVISOR * 1000UL) / (FW_FOSC_HZ / 1000000UL)) /* 3200 ns */
#define FW_SPI_EXPANDER_MAX_HZ 10000000UL
#define FW_SPI_RESET_PULSE_US 2UL /* MCP23S17 /RESET low >= 1 us (DS21952 tRSTL), with margin */

/* ---- Buttons: debounce interval (pure logic in firmware/motor). ---- */
#define FW_BUTTON_DEBOUNCE_US 20000UL

/* All intermediate values stay below 2^32: XC8's unsigned long is 32 bits. */
/* ---- Compile-time checks (C99: a negative array size fails the build). ---- */
#define FW_STATIC_ASSERT(name, cond) typedef char fw_static_assert_##name[(cond) ? 1 : -1]
FW_STATIC_ASSERT(pr2_fits_8_bits, FW_PWM_PR2 <= 255UL);
FW_STATIC_ASSERT(pwm_period_exact, (FW_FOSC_HZ % (4UL * FW_PWM_T2_PRESCALE * FW_PWM_FREQ_HZ)) == 0UL);
FW_STATIC_ASSERT(pwm_steps_are_permille, FW_PWM_STEPS == FW_PWM_DUTY_MAX_PERMILLE);
FW_STATIC_ASSERT(t2_period_integer_us,
                 (((FW_PWM_PR2 + 1UL) * 4UL * FW_PWM_T2_PRESCALE) % (FW_FOSC_HZ / 1000000UL)) == 0UL);
FW_STATIC_ASSERT(tick_whole_t2_periods, (FW_TICK_PERIOD_US % FW_T2_PERIOD_US) == 0UL);
FW_STATIC_ASSERT(t2_postscale_fits, FW_TICK_T2_PERIODS >= 1UL && FW_TICK_T2_PERIODS <= 16UL);
FW_STATIC_ASSERT(t0_counts_as_t2, FW_T0_COUNT_NS == FW_T2_COUNT_NS);
FW_STATIC_ASSERT(tick_whole_t0_counts, ((FW_TICK_PERIOD_US * 1000UL) % FW_T0_COUNT_NS) == 0UL);
FW_STATIC_ASSERT(brg_fits_16_bits, FW_UART_BRG <= 65535UL);
/* Baud error within +-1 % (8N1 tolerates about +-2 % between both ends). */
FW_STATIC_ASSERT(baud_error_small, (FW_UART_ACTUAL_BAUD > (FW_UART_BAUD * 99UL) / 100UL) &&
                                       (FW_UART_ACTUAL_BAUD < (FW_UART_BAUD * 101UL) / 100UL));
FW_STATIC_ASSERT(spi_within_expander_limit, FW_SPI_CLOCK_HZ <= FW_SPI_EXPANDER_MAX_HZ);

#endif /* FW_TIMING_H */
