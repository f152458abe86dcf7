// SPDX-License-Identifier: MIT
// The clock-derived constants of hal/board/fw_timing.h against the datasheet formulas
// (hardware.md §2), recomputed here in double precision.
#include <gtest/gtest.h>

#include <cmath>

extern "C" {
#include "fw_timing.h"
}

namespace {

constexpr double kFosc = 40e6;  // hardware.md §1: 10 MHz crystal x 4 (HSPLL + PLLEN)

TEST(Timing, ClockIs40MHzAnd10Mips) {
    EXPECT_EQ(FW_FOSC_HZ, static_cast<unsigned long>(kFosc));
    EXPECT_EQ(FW_FCY_HZ, static_cast<unsigned long>(kFosc / 4));
}

TEST(Timing, PwmPeriodMatchesTimer2Formula) {
    // period = (PR2 + 1) * 4 * Tosc * prescale
    const double period_s = (FW_PWM_PR2 + 1.0) * 4.0 * (1.0 / kFosc) * FW_PWM_T2_PRESCALE;
    EXPECT_NEAR(1.0 / period_s, static_cast<double>(FW_PWM_FREQ_HZ), 1e-6);
    EXPECT_EQ(FW_PWM_PR2, 249UL);  // hardware.md §2 table: PR2 = 249, prescale 4 -> 10 kHz, 1000 steps
    // duty fraction = D / (4 (PR2 + 1)): 1000 steps, so D = duty_permille
    EXPECT_EQ(FW_PWM_STEPS, static_cast<unsigned long>(4 * (FW_PWM_PR2 + 1)));
    EXPECT_EQ(FW_PWM_STEPS, 1000UL);
    // T2CKPS encoding: 00 = 1, 01 = 4, 1x = 16
    const unsigned long prescale_of_bits[4] = {1, 4, 16, 16};
    EXPECT_EQ(prescale_of_bits[FW_PWM_T2CKPS_BITS], FW_PWM_T2_PRESCALE);
}

TEST(Timing, TimeBaseFromTimer2) {
    const double count_s = 4.0 / kFosc * FW_PWM_T2_PRESCALE;
    EXPECT_NEAR(FW_T2_COUNT_NS * 1e-9, count_s, 1e-15);
    EXPECT_NEAR(FW_T2_PERIOD_US * 1e-6, count_s * (FW_PWM_PR2 + 1), 1e-12);
    EXPECT_EQ(FW_TICK_T2_PERIODS * FW_T2_PERIOD_US, FW_TICK_PERIOD_US);
}

TEST(Timing, Timer0AndTheTickCountTheSameClockAsTimer2) {
    // T0CON = 1000 0001: TMR0ON, 16-bit, Fosc/4, prescaler assigned, 1:4 (T0PS = 001: 1:2^(T0PS+1))
    EXPECT_EQ(FW_T0CON_BITS, 0x81u);
    EXPECT_EQ(1UL << ((FW_T0CON_BITS & 0x07u) + 1u), FW_T0_PRESCALE);
    EXPECT_EQ(FW_T0_COUNT_NS, FW_T2_COUNT_NS);
    EXPECT_EQ(FW_T0_COUNTS_PER_TICK, 2500UL);
    EXPECT_EQ(FW_T0_COUNTS_PER_TICK * FW_T0_COUNT_NS, FW_TICK_PERIOD_US * 1000UL);
    EXPECT_EQ(FW_T2_OUTPS_BITS + 1u, FW_TICK_T2_PERIODS);  // T2OUTPS = n - 1 for 1:n
}

TEST(Timing, BaudDivisorMatchesEusartFormula) {
    // BRG16 = BRGH = 1: baud = Fosc / (4 (n + 1)); n = 86 at 115200 (hardware.md §2: -0.22 %)
    EXPECT_EQ(FW_UART_BRG16, 1u);
    EXPECT_EQ(FW_UART_BRGH, 1u);
    const double n_exact = kFosc / (4.0 * FW_UART_BAUD) - 1.0;
    EXPECT_EQ(FW_UART_BRG, static_cast<unsigned long>(std::lround(n_exact)));
    EXPECT_EQ(FW_UART_BRG, 86UL);
    const double baud = kFosc / (4.0 * (FW_UART_BRG + 1));
    const double err = (baud - FW_UART_BAUD) / FW_UART_BAUD;
    EXPECT_NEAR(err * 100.0, -0.22, 0.01);
    EXPECT_EQ(FW_UART_ACTUAL_BAUD, static_cast<unsigned long>(baud));
    EXPECT_NEAR(static_cast<double>(FW_UART_BYTE_NS), 10.0 / baud * 1e9, 1.0);
}

TEST(Timing, SpiClockFromMsspSelect) {
    // SSPM 0000 = Fosc/4, 0001 = Fosc/16, 0010 = Fosc/64
    const double div_of_sspm[3] = {4, 16, 64};
    EXPECT_EQ(FW_SPI_DIVISOR, static_cast<unsigned long>(div_of_sspm[FW_SPI_SSPM_BITS]));
    EXPECT_EQ(FW_SPI_CLOCK_HZ, static_cast<unsigned long>(kFosc / div_of_sspm[FW_SPI_SSPM_BITS]));
    EXPECT_LE(FW_SPI_CLOCK_HZ, 10000000UL);  // MCP23S17 maximum
    EXPECT_NEAR(static_cast<double>(FW_SPI_BYTE_NS), 8.0 / FW_SPI_CLOCK_HZ * 1e9, 0.5);
}

}  // namespace
