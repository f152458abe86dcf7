// SPDX-License-Identifier: MIT
// The PIC18F87J11 HAL (hal/pic18) run on the host at register level. Every SFR is a byte of
// regsim_sfr at its real address (the generated linker script aliases TXSTA1 and TXSTA1bits onto
// the same byte), so these tests read back what the HAL wrote and compare it with the datasheet
// values of hardware.md §2. No peripheral behaviour is simulated: where the hardware would set a
// flag (TMR2IF, TX1IF) or count (TMR0, TMR2), the test does (TimerModel).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

extern "C" {
#include "pic18f87j11_regcheck.h"

#include "fw_timing.h"
#include "hal_board.h"
#include "hal_buttons.h"
#include "hal_leds.h"
#include "hal_ps2.h"
#include "hal_pwm.h"
#include "hal_spi.h"
#include "hal_time.h"
#include "hal_uart.h"
#include "hal_pic18_cc.h"       /* HAL_PIC18_MUL_U8, for HAL_PIC18_T0_COUNTS_TO_US */
#include "hal_pic18_internal.h" /* HAL_PIC18_UART_RX_STEP: the low vector's receive step; the time base */

unsigned char regsim_sfr[4096];
static unsigned long g_delay_cycles;
static unsigned g_clrwdt;
static std::vector<int>* g_edges;
static std::vector<int>* g_edge_data;
void regcheck_clrwdt(void) { ++g_clrwdt; }
void regcheck_nop(void) {}
void regcheck_sleep(void) {}
void regcheck_delay_cycles(unsigned long cycles) { g_delay_cycles += cycles; }
static bool g_port0_step_moves_data1;   // port 0's step takes so long that port 1's Data changes meanwhile
static bool g_port0_step_brings_edge1;  // port 1's Clock falls during port 0's step, with Data high
static bool g_port1_step_brings_edge0;  // port 0's Clock falls during port 1's step, with Data high
static unsigned g_trisb_at_port0_step;
static std::vector<std::uint32_t>* g_edge_t_us;
static std::function<void(uint8_t)> g_step_work;  // what a port's step does to the simulated MCU (time passing, edges)
// The vector's hook (hal_ps2_isr_app.h here): one call per turn for the ports flagged, each port's step in turn.
void regcheck_ps2_edges(uint8_t flagged, uint8_t data_bits, uint16_t t_us16) {
    for (uint8_t port = 0; port < 2u; ++port) {
        if ((flagged & (1u << port)) == 0u) continue;
        const auto data_bit = static_cast<uint8_t>((data_bits >> port) & 1u);
        if (g_edges) g_edges->push_back(port);
        if (g_edge_data) g_edge_data->push_back(data_bit);
        if (g_edge_t_us) g_edge_t_us->push_back(t_us16);
        if (g_step_work) g_step_work(port);
        if (port == 0u) g_trisb_at_port0_step = TRISB;
        if (port == 0u && g_port0_step_brings_edge1) {
            g_port0_step_brings_edge1 = false;
            PORTB = static_cast<unsigned char>(PORTB | 0x10u);
            INTCON3bits.INT2IF = 1;
        }
        if (port == 0u && g_port0_step_moves_data1) PORTB = static_cast<unsigned char>(PORTB ^ 0x10u);
        if (port == 1u && g_port1_step_brings_edge0) {
            g_port1_step_brings_edge0 = false;
            PORTB = static_cast<unsigned char>(PORTB | 0x08u);
            INTCON3bits.INT1IF = 1;
        }
    }
}
void hal_pic18_isr_high(void);
void hal_pic18_isr_low(void);
static unsigned g_uart_tx_isr_calls;
void hal_uart_tx_isr(void) {
    ++g_uart_tx_isr_calls;
    PIE1bits.TX1IE = 0;
}
}

namespace {

// Reads a register or bit field by value (gtest takes its arguments by reference).
unsigned v(unsigned x) { return x; }

class Pic18Hal : public ::testing::Test {
  protected:
    void SetUp() override {
        std::memset(regsim_sfr, 0, sizeof regsim_sfr);
        g_delay_cycles = 0;
        g_clrwdt = 0;
        g_edges = &edges_;
        g_edge_data = &edge_data_;
    }
    void TearDown() override {
        g_edges = nullptr;
        g_edge_data = nullptr;
        g_edge_t_us = nullptr;
        g_step_work = nullptr;
        g_port0_step_moves_data1 = false;
        g_port0_step_brings_edge1 = false;
        g_port1_step_brings_edge0 = false;
    }
    std::vector<int> edges_;
    std::vector<int> edge_data_;
};

TEST_F(Pic18Hal, BoardInitSetsClockPinsPrioritiesAndPeripherals) {
    regsim_sfr[0xFC0] = 0x00;  // WDTCON
    hal_board_init();
    EXPECT_EQ(v(OSCTUNEbits.PLLEN), 1u);
    EXPECT_GE(g_delay_cycles, 2u * 10000u);  // >= 2 ms of instruction cycles at 10 MIPS for the PLL
    EXPECT_EQ(v(ANCON0), 0xFF);              // all digital (shares 0xFC1 with ADCON1)
    EXPECT_EQ(v(ANCON1), 0xFF);
    EXPECT_EQ(v(WDTCONbits.ADSHR), 0u);  // back to the normal view
    EXPECT_EQ(v(RCONbits.IPEN), 1u);
    EXPECT_EQ(v(IPR1bits.TMR2IP), 0u);  // the time base's tick is low priority: the edges are alone in the high one
    EXPECT_EQ(v(IPR1bits.TX1IP), 0u);   // the UART too
    EXPECT_EQ(v(IPR1bits.RC1IP), 0u);
    EXPECT_EQ(v(INTCON3bits.INT1IP), 1u);
    EXPECT_EQ(v(INTCON3bits.INT2IP), 1u);
    EXPECT_EQ(v(INTCONbits.GIEH), 1u);
    EXPECT_EQ(v(INTCONbits.GIEL), 1u);
    // Timer2: PR2 = 249, prescale 1:4 (T2CKPS = 01), postscale 1:10 (T2OUTPS = 1001: the 1 ms tick), on; its
    // interrupt enabled. Timer0: on, 16-bit, Fosc/4, prescale 1:4 (T0CON = 1000 0001).
    EXPECT_EQ(v(PR2), 249);
    EXPECT_EQ(v(T2CONbits.T2CKPS), 1u);
    EXPECT_EQ(v(T2CONbits.T2OUTPS), 9u);
    EXPECT_EQ(v(T2CONbits.TMR2ON), 1u);
    EXPECT_EQ(v(PIE1bits.TMR2IE), 1u);
    EXPECT_EQ(v(T0CON), 0x81u);
    // EUSART1: BRG16 = BRGH = 1, n = 86, TXEN, SPEN; the receiver off (nothing reads it); TX1 out, RX1 in.
    EXPECT_EQ(v(BAUDCON1bits.BRG16), 1u);
    EXPECT_EQ(v(TXSTA1bits.BRGH), 1u);
    EXPECT_EQ(v(TXSTA1bits.TXEN), 1u);
    EXPECT_EQ(v(TXSTA1bits.SYNC), 0u);
    EXPECT_EQ((SPBRGH1 << 8) | SPBRG1, 86);
    EXPECT_EQ(v(RCSTA1bits.SPEN), 1u);
    EXPECT_EQ(v(RCSTA1bits.CREN), 0u);
    EXPECT_EQ(v(TRISCbits.TRISC6), 0u);
    EXPECT_EQ(v(TRISCbits.TRISC7), 1u);
    // MSSP1: SSPEN, CKP = 0, CKE = 1, Fosc/16; SCK/SDO out, SDI in; /CS, EEPROM /CS, /RESET high.
    EXPECT_EQ(v(SSP1CON1bits.SSPEN), 1u);
    EXPECT_EQ(v(SSP1CON1bits.CKP), 0u);
    EXPECT_EQ(v(SSP1CON1bits.SSPM), 1u);
    EXPECT_EQ(v(SSP1STATbits.CKE), 1u);
    EXPECT_EQ(v(TRISCbits.TRISC3), 0u);
    EXPECT_EQ(v(TRISCbits.TRISC5), 0u);
    EXPECT_EQ(v(TRISCbits.TRISC4), 1u);
    EXPECT_EQ(v(LATAbits.LATA2), 1u);
    EXPECT_EQ(v(LATAbits.LATA3), 1u);
    EXPECT_EQ(v(LATFbits.LATF6), 1u);
    EXPECT_EQ(v(TRISAbits.TRISA2), 0u);
    EXPECT_EQ(v(TRISFbits.TRISF6), 0u);
    // PWM: CCP4/CCP5 in PWM mode at 0 %, on Timer2 (T3CCP2:1 = 00), RG3/RG4 outputs.
    EXPECT_EQ(v(CCP4CONbits.CCP4M), 0x0Cu);
    EXPECT_EQ(v(CCP5CONbits.CCP5M), 0x0Cu);
    EXPECT_EQ(v(CCPR4L), 0);
    EXPECT_EQ(v(T3CONbits.T3CCP1), 0u);
    EXPECT_EQ(v(T3CONbits.T3CCP2), 0u);
    EXPECT_EQ(v(TRISGbits.TRISG3), 0u);
    EXPECT_EQ(v(TRISGbits.TRISG4), 0u);
    // LEDs out and off; buttons in.
    EXPECT_EQ(v(TRISD), 0);
    EXPECT_EQ(v(LATD), 0);
    EXPECT_EQ(v(TRISBbits.TRISB0), 1u);
    EXPECT_EQ(v(TRISAbits.TRISA5), 1u);
}

TEST_F(Pic18Hal, PwmDutyRegistersGiveTheRequestedFractionForEveryPermille) {
    hal_board_init();
    for (unsigned duty = 0; duty <= 1100; ++duty) {
        hal_pwm_set_duty_permille(HAL_PWM_LEFT, static_cast<uint16_t>(duty));
        hal_pwm_set_duty_permille(HAL_PWM_RIGHT, static_cast<uint16_t>(1000 - (duty > 1000 ? 1000 : duty)));
        // 10-bit D = CCPRxL:DCxB1:0; fraction = D / (4 (PR2 + 1)) (hardware.md §2)
        const unsigned d4 = (static_cast<unsigned>(CCPR4L) << 2) | static_cast<unsigned>(CCP4CONbits.DC4B);
        const unsigned d5 = (static_cast<unsigned>(CCPR5L) << 2) | static_cast<unsigned>(CCP5CONbits.DC5B);
        const unsigned steps = 4u * (static_cast<unsigned>(PR2) + 1u);
        ASSERT_EQ(d4 * 1000u / steps, duty > 1000 ? 1000u : duty) << duty;
        ASSERT_EQ(d5 * 1000u / steps, 1000u - (duty > 1000 ? 1000u : duty)) << duty;
        ASSERT_EQ(v(CCP4CONbits.CCP4M), 0x0Cu);
    }
}

// Timer0 and Timer2 as the hardware runs them, for the tests below, from hal_time_init() (both at 0): Timer0 one
// count per 0.4 us, 16 bits (TMR0L and TMR0H: the HAL reads L first, which latches H on the chip; here both bytes
// change together between the HAL's steps); Timer2 from 0 to PR2, and TMR2IF set at every 10th wrap (postscale
// 1:10). The flag holds one tick: a tick while it is still up sets nothing more, as on the chip.
struct TimerModel {
    std::uint64_t counts = 0;  // true time, 0.4 us units
    unsigned wraps = 0;
    unsigned lost = 0;  // ticks that found TMR2IF still up
    void advance(unsigned n) {
        for (unsigned i = 0; i < n; ++i) {
            ++counts;
            TMR0L = static_cast<unsigned char>(counts & 0xFFu);
            TMR0H = static_cast<unsigned char>((counts >> 8) & 0xFFu);
            if (TMR2 == PR2) {
                TMR2 = 0;
                if (++wraps % 10u == 0u) {
                    if (PIR1bits.TMR2IF) ++lost;
                    PIR1bits.TMR2IF = 1;
                }
            } else {
                TMR2 = static_cast<unsigned char>(TMR2 + 1u);
            }
        }
    }
    std::uint32_t true_us() const { return static_cast<std::uint32_t>(counts * 4u / 10u); }
};

TEST_F(Pic18Hal, TimeBaseCountsTicksAndTheTimer0CountsSinceTheLast) {
    hal_time_init();
    TimerModel t;
    EXPECT_EQ(hal_time_us(), 0u);
    t.advance(125);  // 125 x 0.4 us
    EXPECT_EQ(hal_time_us(), 50u);
    INTCONbits.GIEH = 1;
    INTCONbits.GIEL = 1;
    for (int i = 0; i < 25; ++i) {  // 25 ticks, each served as it comes
        t.advance(2500u - (i == 0 ? 125u : 0u));
        ASSERT_EQ(v(PIR1bits.TMR2IF), 1u);
        hal_pic18_isr_high();  // not the high vector's: the flag stays up
        ASSERT_EQ(v(PIR1bits.TMR2IF), 1u);
        hal_pic18_isr_low();
        EXPECT_EQ(v(PIR1bits.TMR2IF), 0u);
        EXPECT_EQ(v(INTCONbits.GIEH), 1u);  // the handlers never touch GIEH or GIEL (retfie does, in the vector)
        EXPECT_EQ(v(INTCONbits.GIEL), 1u);
    }
    EXPECT_TRUE(edges_.empty());  // no PS/2 flag: no port step
    t.advance(10);
    EXPECT_EQ(hal_time_us(), 25004u);
    EXPECT_EQ(hal_time_ticks(), 25u);
}

// Sweep true time count by count over 30 ticks. After each tick the interrupt stays pending for `latency` counts (held
// off by the high-priority PS/2 vector, or longer: up to 63,000 counts, more than 25 whole ticks, whose flags are then
// lost); hal_time_us() must still return floor(true time) and never go backwards, and the ticks catch up once served.
// The bound: the counts since the base (at most the latency and one tick, 65,500 here) must fit Timer0's 16 bits.
TEST_F(Pic18Hal, TimeIsRightWhileATickInterruptIsPendingForAnyTime) {
    for (unsigned latency : {0u, 1u, 20u, 1249u, 1250u, 2499u, 2500u, 6000u, 30000u, 63000u}) {
        hal_time_init();
        TimerModel t;
        std::uint32_t last = 0;
        unsigned pending_for = 0;
        for (unsigned c = 0; c < 2500u * 30u; ++c) {
            t.advance(1);
            if (PIR1bits.TMR2IF && ++pending_for > latency) {
                hal_pic18_isr_low();
                pending_for = 0;
                ASSERT_EQ(hal_time_ticks(), t.counts / 2500u) << "count " << t.counts << " latency " << latency;
            }
            const std::uint32_t got = hal_time_us();
            ASSERT_EQ(got, t.true_us()) << "count " << t.counts << " latency " << latency;
            ASSERT_GE(got, last);
            last = got;
        }
    }
}

// Both mice answer a poll at the same moment, so for about 5 ms their edges keep the high vector busy: here each
// port's step takes 40 us and both Clocks fall again during every turn, so the loop never finds its flags clear
// and the low vector's tick waits for the whole run. The stamps must be right all the same (the published base and
// the counts since it), both ports' edges of a turn are stamped with the time of the turn, not port 1's after port 0's
// step, and once the low vector runs, it catches up every tick the run held off.
TEST_F(Pic18Hal, TheTimeStaysRightWhileBothMiceClockWithoutAPause) {
    hal_board_init();
    INTCON3bits.INT1IE = 1;
    INTCON3bits.INT2IE = 1;
    TimerModel t;
    for (int i = 0; i < 6; ++i) {  // some time before the poll, each tick served as it comes
        t.advance(2500);
        hal_pic18_isr_low();
    }
    ASSERT_EQ(t.lost, 0u);
    ASSERT_EQ(hal_time_us(), t.true_us());
    std::vector<std::uint32_t> stamps;
    std::vector<std::uint32_t> turn_start_us;
    g_edge_t_us = &stamps;
    const std::uint64_t run_end = t.counts + 5000u * 10u / 4u;  // 5 ms of edges
    g_step_work = [&](uint8_t port) {
        t.advance(100);  // 40 us of work in the step
        if (port == 1u && t.counts < run_end) {
            INTCON3bits.INT1IF = 1;  // both Clocks fell meanwhile
            INTCON3bits.INT2IF = 1;
            turn_start_us.push_back(t.true_us());
        }
    };
    turn_start_us.push_back(t.true_us());
    INTCON3bits.INT1IF = 1;
    INTCON3bits.INT2IF = 1;
    hal_pic18_isr_high();
    g_step_work = nullptr;
    g_edge_t_us = nullptr;
    ASSERT_GE(edges_.size(), 120u);  // about 62 turns of two steps, in one call of the vector
    EXPECT_GT(t.lost, 0u);           // the tick's flag was up for the whole run
    EXPECT_EQ(hal_time_us(), t.true_us());
    ASSERT_EQ(stamps.size(), 2u * turn_start_us.size());
    for (std::size_t turn = 0; turn < turn_start_us.size(); ++turn) {
        EXPECT_EQ(stamps[2 * turn], turn_start_us[turn] & 0xFFFFu) << "turn " << turn;
        EXPECT_EQ(stamps[2 * turn + 1], turn_start_us[turn] & 0xFFFFu) << "turn " << turn << ": port 1 stamped late";
    }
    EXPECT_LT(hal_time_ticks(), t.counts / 2500u);
    hal_pic18_isr_low();
    EXPECT_EQ(hal_time_ticks(), t.counts / 2500u);
    EXPECT_EQ(hal_time_us(), t.true_us());
}

// The high vector reads the time base from the half of hal_pic18_time_pub that the index names, and the tick writes
// the other half before it flips the index: so the high vector, which may interrupt the tick anywhere, never reads a
// half being written.
TEST_F(Pic18Hal, TheHighVectorStampsFromThePublishedHalfTheTickWroteLast) {
    hal_board_init();
    INTCON3bits.INT1IE = 1;
    TimerModel t;
    t.advance(2500);  // a tick: base 1000 us at count 2500
    hal_pic18_isr_low();
    const unsigned idx = hal_pic18_time_pub_idx;
    ASSERT_LE(idx, 1u);
    EXPECT_EQ(hal_pic18_time_pub[idx].t0_at_base, 2500u);
    EXPECT_EQ(hal_pic18_time_pub[idx].base_us16, 1000u);
    EXPECT_EQ(hal_pic18_time_pub[idx ^ 1u].t0_at_base, 0u);  // the previous half, as it was
    std::vector<std::uint32_t> stamps;
    g_edge_t_us = &stamps;
    t.advance(50);  // 20 us after the tick
    // The other half changed, as by a tick the edge interrupted before it flipped the index: not read.
    hal_pic18_time_pub[idx ^ 1u].t0_at_base = 1234u;
    hal_pic18_time_pub[idx ^ 1u].base_us16 = 4321u;
    INTCON3bits.INT1IF = 1;
    hal_pic18_isr_high();
    ASSERT_EQ(stamps.size(), 1u);
    EXPECT_EQ(stamps[0], 1020u);
    g_edge_t_us = nullptr;
    t.advance(2500);  // the next tick writes that half and flips the index
    hal_pic18_isr_low();
    EXPECT_EQ(hal_pic18_time_pub_idx, idx ^ 1u);
    EXPECT_EQ(hal_pic18_time_pub[idx ^ 1u].t0_at_base, 5000u);
    EXPECT_EQ(hal_pic18_time_pub[idx ^ 1u].base_us16, 2000u);
}

// floor(d * 0.4) from two 8 x 8 products, for every 16-bit Timer0 count (hal_pic18_internal.h; the assembly vector
// computes the same).
TEST_F(Pic18Hal, Timer0CountsToUsIsExactForEvery16BitCount) {
    for (std::uint32_t d = 0; d <= 0xFFFFu; ++d) {
        const auto d16 = static_cast<std::uint16_t>(d);
        std::uint16_t us = 0;
        HAL_PIC18_T0_COUNTS_TO_US(d16, us);
        ASSERT_EQ(us, d * 4u / 10u) << d;
    }
}

// The high vector leaves the tick to the low one, even when an edge's step carries the timers past it; the low
// vector then counts every tick that passed, and leaves once nothing is pending.
TEST_F(Pic18Hal, TheLowVectorServesTheTickAndTheHighOneLeavesItAlone) {
    hal_board_init();
    INTCON3bits.INT1IE = 1;
    TimerModel t;
    t.advance(2500);  // one tick: TMR2IF up, no edge
    ASSERT_EQ(v(PIR1bits.TMR2IF), 1u);
    hal_pic18_isr_high();
    EXPECT_EQ(v(PIR1bits.TMR2IF), 1u);
    hal_pic18_isr_low();
    EXPECT_EQ(v(PIR1bits.TMR2IF), 0u);
    EXPECT_TRUE(edges_.empty());
    EXPECT_EQ(hal_time_us(), t.true_us());
    g_step_work = [&](uint8_t) { t.advance(2510); };  // the step's 1004 us carry the timers past the next tick
    INTCON3bits.INT1IF = 1;
    hal_pic18_isr_high();
    EXPECT_EQ(edges_, std::vector<int>({0}));
    EXPECT_EQ(v(PIR1bits.TMR2IF), 1u);
    EXPECT_EQ(hal_time_ticks(), 1u);
    EXPECT_EQ(hal_time_us(), t.true_us());  // right before the tick is served, from the counts since the base
    g_step_work = nullptr;
    hal_pic18_isr_low();
    EXPECT_EQ(v(PIR1bits.TMR2IF), 0u);
    EXPECT_EQ(t.lost, 0u);
    EXPECT_EQ(hal_time_us(), t.true_us());
    EXPECT_EQ(hal_time_ticks(), 2u);
}

TEST_F(Pic18Hal, UartButtonsLedsWatchdog) {
    hal_board_init();
    PIR1bits.TX1IF = 0;
    EXPECT_EQ(hal_uart_tx_ready(), 0u);
    PIR1bits.TX1IF = 1;
    EXPECT_EQ(hal_uart_tx_ready(), 1u);
    hal_uart_write('Q');
    EXPECT_EQ(v(TXREG1), 'Q');
    PORTBbits.RB0 = 1;
    PORTAbits.RA5 = 1;
    EXPECT_EQ(hal_buttons_read(), 0u);
    PORTBbits.RB0 = 0;  // active low
    EXPECT_EQ(hal_buttons_read(), HAL_BUTTON_RB0);
    PORTAbits.RA5 = 0;
    EXPECT_EQ(hal_buttons_read(), HAL_BUTTON_RB0 | HAL_BUTTON_RA5);
    hal_leds_write(0x3C);
    EXPECT_EQ(v(LATD), 0x3C);
    EXPECT_EQ(hal_leds_read(), 0x3C);
    hal_board_watchdog_enable();
    EXPECT_EQ(v(WDTCONbits.SWDTEN), 1u);
    hal_board_watchdog_kick();
    EXPECT_EQ(g_clrwdt, 1u);
}

TEST_F(Pic18Hal, UartReceiverOnlyWhenEnabledAndItsInterruptIsLowPriority) {
    hal_board_init();
    EXPECT_EQ(v(RCSTA1bits.CREN), 0u);
    EXPECT_EQ(v(PIE1bits.RC1IE), 0u);
    EXPECT_EQ(v(IPR1bits.RC1IP), 0u);
    // Not enabled: the vector leaves a received byte alone (RC1IF stays up; nothing is stored).
    PIR1bits.RC1IF = 1;
    RCREG1 = 'Z';
    hal_pic18_isr_low();
    uint8_t b = 0;
    EXPECT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_NONE);
    hal_uart_rx_enable();
    EXPECT_EQ(v(RCSTA1bits.SPEN), 1u);
    EXPECT_EQ(v(RCSTA1bits.CREN), 1u);
    EXPECT_EQ(v(PIE1bits.RC1IE), 1u);
    // hal_uart_rx_read keeps the interrupt as it found it.
    EXPECT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_NONE);
    EXPECT_EQ(v(PIE1bits.RC1IE), 1u);
}

// The vector's receive step on the register map: what the hardware shows in RCSTA1 / RCREG1 is set by the test (the
// step itself is what the vector runs for RC1IF: hal_pic18_isr.c).
TEST_F(Pic18Hal, UartReceiveStepStoresBytesAndMarksErrorsWhereTheyHappened) {
    hal_board_init();
    hal_uart_rx_enable();
    auto receive = [](uint8_t byte, uint8_t rcsta_errors) {
        RCSTA1 = static_cast<unsigned char>(0x90u | rcsta_errors);  // SPEN, CREN
        RCREG1 = byte;
        HAL_PIC18_UART_RX_STEP();
    };
    receive('a', 0);
    receive('b', HAL_PIC18_RCSTA_FERR);  // a framing error: the byte is not kept
    RCSTA1bits.CREN = 1;
    receive('c', HAL_PIC18_RCSTA_OERR);  // an overrun before this byte: bytes lost, the receiver restarted
    EXPECT_EQ(v(RCSTA1bits.CREN), 1u);
    EXPECT_EQ(v(RCSTA1bits.SPEN), 1u);
    uint8_t b = 0;
    ASSERT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_BYTE);
    EXPECT_EQ(b, 'a');
    ASSERT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_BYTE);
    EXPECT_EQ(b, HAL_UART_RX_GARBLED);
    EXPECT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_LOST);
    ASSERT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_BYTE);
    EXPECT_EQ(b, 'c');
    EXPECT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_NONE);
    // A full ring: the 129th byte is lost, reported after the 128 kept.
    for (unsigned i = 0; i <= HAL_UART_RX_RING_BYTES; ++i) receive(static_cast<uint8_t>('0' + i % 10), 0);
    for (unsigned i = 0; i < HAL_UART_RX_RING_BYTES; ++i) {
        ASSERT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_BYTE) << i;
        EXPECT_EQ(b, '0' + i % 10);
    }
    EXPECT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_LOST);
    EXPECT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_NONE);
    // Across the indices' wrap.
    for (unsigned i = 0; i < 300; ++i) {
        receive(static_cast<uint8_t>(i), 0);
        ASSERT_EQ(hal_uart_rx_read(&b), HAL_UART_RX_BYTE);
        ASSERT_EQ(b, static_cast<uint8_t>(i));
    }
}

TEST_F(Pic18Hal, SpiLeavesTheBusIdleAndResetDrivesRf6) {
    hal_board_init();
    const uint8_t bytes[3] = {0x40, 0x12, 0xC0};
    hal_spi_write(bytes, 3);
    EXPECT_EQ(v(SSP1BUF), 0xC0);       // the last byte went out through SSP1BUF
    EXPECT_EQ(v(LATAbits.LATA2), 1u);  // /CS released
    hal_spi_expander_reset(1);
    EXPECT_EQ(v(LATFbits.LATF6), 0u);
    hal_spi_expander_reset(0);
    EXPECT_EQ(v(LATFbits.LATF6), 1u);
}

// The full-duplex transfer (hal_spi.h): its bytes go out through SSP1BUF (no MSSP is simulated: the register reads
// back what was written, so what comes in is not checked here but in the world's EEPROM model), count is respected,
// and both chip selects are high again after either device's transaction.
TEST_F(Pic18Hal, SpiTransferSendsThroughSsp1bufAndReleasesBothChipSelects) {
    hal_board_init();
    for (const uint8_t device : {uint8_t{HAL_SPI_EEPROM}, uint8_t{HAL_SPI_EXPANDER}}) {
        uint8_t buf[3] = {0x05, 0x00, 0x00};
        LATAbits.LATA2 = 0;  // as if left low: the transfer must leave both released
        LATAbits.LATA3 = 0;
        SSP1BUF = 0xA5;
        hal_spi_transfer(device, buf, 2);
        EXPECT_EQ(buf[0], 0x05);
        EXPECT_EQ(buf[1], 0x00);
        EXPECT_EQ(v(SSP1BUF), 0x00);  // the last byte of the two went out
        buf[0] = 0x03;
        buf[1] = 0x7F;
        buf[2] = 0x40;
        hal_spi_transfer(device, buf, 3);
        EXPECT_EQ(v(SSP1BUF), 0x40);
        EXPECT_EQ(v(LATAbits.LATA2), 1u);
        EXPECT_EQ(v(LATAbits.LATA3), 1u);
        EXPECT_EQ(v(TRISAbits.TRISA3), 0u);  // the EEPROM's /CS is an output
    }
}

// hal/pic18/hal_ps2_pic18.c (hardware.md §2-3): open collector on RB1-RB4 (LAT = 0, TRIS = 1 releases, TRIS = 0 drives low),
// falling edges on INT1/INT2 at high priority, and PORTB's weak pull-ups off (far weaker than the bus's 1-10 kOhm).
TEST_F(Pic18Hal, Ps2PinsAreOpenCollectorWithFallingEdgesAndWeakPullupsOff) {
    std::memset(regsim_sfr, 0xFF, sizeof regsim_sfr);  // every LAT bit high and every edge rising before init
    INTCON2bits.RBPU = 0;                              // weak pull-ups on
    INTCON3bits.INT1IP = 0;
    INTCON3bits.INT2IP = 0;
    hal_ps2_init();
    EXPECT_EQ(v(INTCON2bits.RBPU), 1u);
    EXPECT_EQ(v(INTCON2bits.INTEDG1), 0u);
    EXPECT_EQ(v(INTCON2bits.INTEDG2), 0u);
    EXPECT_EQ(v(INTCON3bits.INT1IP), 1u);
    EXPECT_EQ(v(INTCON3bits.INT2IP), 1u);
    EXPECT_EQ(v(INTCON3bits.INT1IE), 0u);
    EXPECT_EQ(v(INTCON3bits.INT2IE), 0u);
    EXPECT_EQ(v(INTCON3bits.INT1IF), 0u);
    EXPECT_EQ(v(INTCON3bits.INT2IF), 0u);
    EXPECT_EQ(LATB & 0x1Eu, 0u);      // RB1-RB4 latches low, so a TRIS = 0 can only pull low
    EXPECT_EQ(TRISB & 0x1Eu, 0x1Eu);  // all four released
    EXPECT_EQ(TRISB & 0xE1u, 0xE1u);  // the rest of PORTB untouched
    hal_ps2_clock_drive_low(1u);
    hal_ps2_data_drive_low(0u);
    EXPECT_EQ(TRISB & 0x1Eu, 0x1Eu & ~0x04u & ~0x08u);
    EXPECT_EQ(LATB & 0x1Eu, 0u);
    hal_ps2_clock_release(1u);
    hal_ps2_data_release(0u);
    EXPECT_EQ(TRISB & 0x1Eu, 0x1Eu);
    PORTB = 0x08u;  // RB3 (port 0 Data) high, the clocks low
    EXPECT_EQ(hal_ps2_data_read(0u), 1u);
    EXPECT_EQ(hal_ps2_data_read(1u), 0u);
    EXPECT_EQ(hal_ps2_clock_read(0u), 0u);
}

TEST_F(Pic18Hal, HighPriorityVectorDispatchesEnabledPs2Edges) {
    INTCON3bits.INT1IE = 1;
    INTCON3bits.INT1IF = 1;
    INTCON3bits.INT2IE = 0;
    INTCON3bits.INT2IF = 1;  // not enabled: not dispatched, flag left alone
    hal_pic18_isr_high();
    EXPECT_EQ(edges_, std::vector<int>({0}));
    EXPECT_EQ(v(INTCON3bits.INT1IF), 0u);
    EXPECT_EQ(v(INTCON3bits.INT2IF), 1u);
    INTCON3bits.INT2IE = 1;
    hal_pic18_isr_high();
    EXPECT_EQ(edges_, std::vector<int>({0, 1}));
    EXPECT_EQ(v(INTCON3bits.INT2IF), 0u);
}

// Each port's Data level is the one on RB3 / RB4 when the vector started: both are read, with the flags, before
// either port's step runs (the masks of hal_pic18_internal.h are the register map's bits). The stub's port 0 step
// flips RB4, as a mouse would change Data after a step that outlasted port 1's Clock-low phase.
TEST_F(Pic18Hal, HighPriorityVectorPassesEachPortTheDataLevelItReadFirst) {
    g_port0_step_moves_data1 = true;
    for (unsigned portb : {0x00u, 0x08u, 0x10u, 0x18u, 0xE7u}) {
        edges_.clear();
        edge_data_.clear();
        PORTB = static_cast<unsigned char>(portb);
        INTCON3bits.INT1IE = 1;
        INTCON3bits.INT2IE = 1;
        INTCON3bits.INT1IF = 1;
        INTCON3bits.INT2IF = 1;
        hal_pic18_isr_high();
        EXPECT_EQ(edges_, std::vector<int>({0, 1})) << portb;
        EXPECT_EQ(edge_data_, std::vector<int>({(portb & 0x08u) ? 1 : 0, (portb & 0x10u) ? 1 : 0})) << portb;
        EXPECT_EQ(v(INTCON3bits.INT1IF) + v(INTCON3bits.INT2IF), 0u);
    }
    INTCON3 = 0;
    INTCON3bits.INT1IF = 1;
    INTCON3bits.INT2IE = 1;
    EXPECT_EQ(INTCON3 & 0x1Bu, 0x01u | 0x10u);  // INT1IF bit 0, INT2IE bit 4 (INT2IF bit 1, INT1IE bit 3 clear)
}

// An edge on port 1 during port 0's step is served in the same vector call, with the Data level read after it.
TEST_F(Pic18Hal, HighPriorityVectorServesAnEdgeThatCameDuringTheOtherPortsStep) {
    PORTB = 0x00u;
    INTCON3bits.INT1IE = 1;
    INTCON3bits.INT2IE = 1;
    INTCON3bits.INT1IF = 1;
    g_port0_step_brings_edge1 = true;
    hal_pic18_isr_high();
    EXPECT_EQ(edges_, std::vector<int>({0, 1}));
    EXPECT_EQ(edge_data_, std::vector<int>({0, 1}));
    EXPECT_EQ(v(INTCON3bits.INT1IF) + v(INTCON3bits.INT2IF), 0u);
}

// An edge of the port that was not flagged when the turn began, come during the other port's step, is served in the
// same turn (one look at its flag after that step), with its Data read after its flag and the turn's stamp (taken
// before the step: at most that step earlier than the edge); the other way round too (port 0 after port 1).
TEST_F(Pic18Hal, HighPriorityVectorServesALateEdgeInTheSameTurnWithTheTurnsStamp) {
    hal_board_init();
    TimerModel t;
    t.advance(100);  // 40 us
    std::vector<std::uint32_t> stamps;
    g_edge_t_us = &stamps;
    g_step_work = [&](uint8_t) { t.advance(25); };  // 10 us a step
    INTCON3bits.INT1IE = 1;
    INTCON3bits.INT2IE = 1;
    PORTB = 0x00u;
    INTCON3bits.INT1IF = 1;
    g_port0_step_brings_edge1 = true;
    hal_pic18_isr_high();
    EXPECT_EQ(edges_, std::vector<int>({0, 1}));
    EXPECT_EQ(edge_data_, std::vector<int>({0, 1}));
    EXPECT_EQ(stamps, std::vector<std::uint32_t>({40u, 40u}));
    edges_.clear();
    edge_data_.clear();
    stamps.clear();
    PORTB = 0x00u;
    INTCON3bits.INT2IF = 1;
    g_port1_step_brings_edge0 = true;
    hal_pic18_isr_high();
    EXPECT_EQ(edges_, std::vector<int>({1, 0}));
    EXPECT_EQ(edge_data_, std::vector<int>({0, 1}));
    EXPECT_EQ(stamps, std::vector<std::uint32_t>({60u, 60u}));
    EXPECT_EQ(v(INTCON3bits.INT1IF) + v(INTCON3bits.INT2IF), 0u);
}

// Sending: the host bits the driver prepared go on Data (TRIS = 0 drives low, TRIS = 1 releases) in the vector's
// first step, so port 1's is already there when port 0's step runs; each is used once.
TEST_F(Pic18Hal, HighPriorityVectorPutsThePreparedHostBitsOnDataFirst) {
    hal_ps2_init();
    hal_ps2_data_drive_low(0u);                                // port 0 Data low (the start bit), port 1 released
    hal_ps2_data_at_next_edge(0u, HAL_PS2_EDGE_DATA_RELEASE);  // port 0: a 1 at its next edge
    hal_ps2_data_at_next_edge(1u, HAL_PS2_EDGE_DATA_LOW);      // port 1: a 0 at its next edge
    INTCON3bits.INT1IE = 1;
    INTCON3bits.INT2IE = 1;
    INTCON3bits.INT1IF = 1;
    INTCON3bits.INT2IF = 1;
    LATBbits.LATB4 = 1;  // a latch left high would drive 3.3 V into the bus: the vector writes it low first
    hal_pic18_isr_high();
    EXPECT_EQ(g_trisb_at_port0_step & 0x18u, 0x08u);  // at port 0's step: RB3 released, RB4 already driven low
    EXPECT_EQ(v(LATBbits.LATB4), 0u);
    EXPECT_EQ(TRISB & 0x18u, 0x08u);
    // Used once: the next edges leave Data alone.
    hal_ps2_data_release(1u);
    INTCON3bits.INT1IF = 1;
    INTCON3bits.INT2IF = 1;
    hal_pic18_isr_high();
    EXPECT_EQ(TRISB & 0x18u, 0x18u);
}

}  // namespace
