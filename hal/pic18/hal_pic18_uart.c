/* SPDX-License-Identifier: MIT */
/* hal_pic18_uart.c: EUSART1 transmit at 115200 baud (hal_uart.h; hardware.md §2 "EUSART"):
 * BRG16 = BRGH = 1, SPBRGH1:SPBRG1 = 86 (fw_timing.h), TXSTA1 = 0x24, RCSTA1 = 0x80 (SPEN; the receiver stays off
 * until hal_uart_rx_enable(), so that no byte latches an overrun before the vector serves RC1IF). Receive: the
 * vector fills the ring (hal_pic18_isr.c), hal_uart_rx_read() empties it. */
#include "hal_pic18_cc.h"
#include <stdint.h>

#include "hal_pic18_internal.h"
#include "hal_uart.h"

void hal_uart_init(void)
{
    TRISCbits.TRISC6 = 0; /* TX1 */
    TRISCbits.TRISC7 = 1; /* RX1 */
    BAUDCON1 = 0x08u;     /* BRG16 */
    SPBRGH1 = (uint8_t)(FW_UART_BRG >> 8);
    SPBRG1 = (uint8_t)(FW_UART_BRG & 0xFFu);
    TXSTA1 = 0x24u; /* TXEN, BRGH, async */
    RCSTA1 = 0x80u; /* SPEN (CREN = 0: receive off) */
    PIE1bits.TX1IE = 0;
    PIE1bits.RC1IE = 0;
    IPR1bits.TX1IP = 0; /* served by the low-priority vector (hal_pic18_isr.c) */
    IPR1bits.RC1IP = 0;
    hal_uart_rx_head = 0u;
    hal_uart_rx_tail = 0u;
    hal_uart_rx_lost = 0u;
    hal_uart_rx_lost_at = 0u;
}

void hal_uart_rx_enable(void)
{
    RCSTA1bits.CREN = 1;
    PIE1bits.RC1IE = 1;
}

hal_uart_rx_status_t hal_uart_rx_read(uint8_t *byte)
{
    uint8_t tail = hal_uart_rx_tail;
    hal_uart_rx_status_t st = HAL_UART_RX_NONE;
    uint8_t was = (uint8_t)(PIE1bits.RC1IE != 0u ? 1u : 0u);
    PIE1bits.RC1IE = 0; /* head, lost and lost_at read together */
    if (hal_uart_rx_lost != 0u && hal_uart_rx_lost_at == tail) {
        hal_uart_rx_lost = 0u;
        st = HAL_UART_RX_LOST;
    } else if (hal_uart_rx_head != tail) {
        *byte = hal_uart_rx_ring[tail & (uint8_t)(HAL_UART_RX_RING_BYTES - 1u)];
        hal_uart_rx_tail = (uint8_t)(tail + 1u);
        st = HAL_UART_RX_BYTE;
    }
    if (was != 0u) {
        PIE1bits.RC1IE = 1;
    }
    return st;
}

void hal_uart_tx_irq_enable(void)
{
    PIE1bits.TX1IE = 1;
}

uint8_t hal_uart_tx_irq_disable(void)
{
    uint8_t was = (uint8_t)(PIE1bits.TX1IE != 0u ? 1u : 0u);
    PIE1bits.TX1IE = 0;
    return was;
}

void hal_uart_tx_irq_restore(uint8_t was_enabled)
{
    if (was_enabled != 0u) {
        PIE1bits.TX1IE = 1;
    }
}

uint8_t hal_uart_tx_ready(void)
{
    return PIR1bits.TX1IF != 0u ? 1u : 0u;
}

void hal_uart_write(uint8_t byte)
{
    TXREG1 = byte;
}
