/* SPDX-License-Identifier: MIT */
/* hal_pic18_isr.c: the interrupt vector (XC8 v2 syntax, hardware.md §2 "XC8 toolchain").
 *
 *   high priority (0x0008), the only vector in use:
 *     - PS/2 clock falling edges, INT1 (RB1) = port 0, INT2 (RB2) = port 1: the flags and both Data lines
 *       (RB3, RB4) are read first, the host bits the driver prepared are put on Data
 *       (hal_ps2_data_at_next_edge), the time is read once, and then for each port whose flag was set the
 *       flag is cleared and hal_ps2_edge_isr(port, data_bit, t_us) (hal_ps2_isr.h) runs. An edge that comes
 *       after the read keeps its flag and is read afresh on the next turn of the vector's loop, which ends
 *       when no enabled flag is set.
 *     - the Timer2 period (time base, 100 us), served in each turn after the pin reads and the time stamp, and between the two ports'
 *       steps. It is high priority too, so that a run of PS/2 edges cannot hold it off: its flag holds one
 *       period, and as a low-priority interrupt it waited for the whole run (both mice answering a poll
 *       clock for about 5 ms), losing every period after the first. Served inside the loop, it waits for at
 *       most one port's step (estimated 30-50 us, docs/ps2.md), under the 100 us a period lasts.
 * Nothing else is interrupt-driven: the UART, SPI and buttons are polled from the main loop, and no source
 * is low priority (GIEL stays 0). */
#include "hal_pic18_cc.h"
#include <stdint.h>

#include "hal_pic18_internal.h"
#include "hal_ps2_isr.h"
#include "hal_time.h"

/* The Timer2 period, when its flag is up (enabled by hal_time_init). Returns 1 when it was served. */
static uint8_t timer2_if_due(void)
{
    if (PIE1bits.TMR2IE != 0u && PIR1bits.TMR2IF != 0u) {
        hal_pic18_timer2_isr();
        return 1u;
    }
    return 0u;
}

HAL_PIC18_ISR_HIGH(hal_pic18_isr_high) {
    /* Flags, then Data: each Data bit must be read while its Clock is low (~30 us, hardware.md §3), and
     * port 1's step runs after port 0's; a flag read here was set by an edge before the PORTB read. The flags
     * read are cleared at once, so an edge after this point sets its flag again (cleared after port 0's step, a
     * second port 1 edge meanwhile would be merged into the first). The loop runs until no enabled flag is
     * left: an edge that came during a step is read on the next turn, without leaving and re-entering the
     * vector (the context restore and save would delay its Data read further). */
    for (;;) {
        uint8_t intcon3 = INTCON3;
        uint8_t portb = PORTB;
        uint8_t flagged = 0u;
        uint32_t t_us;
        if ((intcon3 & (HAL_PIC18_INT1IE | HAL_PIC18_INT1IF)) == (HAL_PIC18_INT1IE | HAL_PIC18_INT1IF)) {
            INTCON3bits.INT1IF = 0;
            flagged = 0x01u;
        }
        if ((intcon3 & (HAL_PIC18_INT2IE | HAL_PIC18_INT2IF)) == (HAL_PIC18_INT2IE | HAL_PIC18_INT2IF)) {
            INTCON3bits.INT2IF = 0;
            flagged = (uint8_t)(flagged | 0x02u);
        }
        if (flagged == 0u) {
            if (timer2_if_due() != 0u) {
                continue; /* an edge may have come meanwhile */
            }
            break;
        }
        /* Sending: each port's next host bit goes on Data now, before either step (same reason). */
        hal_ps2_pic18_edge_data(flagged);
        /* One time stamp for both ports, a few instructions after the PORTB read (hal_time_us counts a period
         * whose interrupt is pending): port 1's edge is stamped when it was read, not after port 0's step,
         * which would stretch or shrink the gaps its receiver times (PS2_BIT_TIMEOUT_US). */
        t_us = hal_time_us();
        (void)timer2_if_due();
        if ((flagged & 0x01u) != 0u) {
            hal_ps2_edge_isr(0u, (uint8_t)((portb & HAL_PIC18_RB3) != 0u ? 1u : 0u), t_us);
            (void)timer2_if_due();
        }
        if ((flagged & 0x02u) != 0u) {
            hal_ps2_edge_isr(1u, (uint8_t)((portb & HAL_PIC18_RB4) != 0u ? 1u : 0u), t_us);
        }
    }
}
