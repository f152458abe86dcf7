/* SPDX-License-Identifier: MIT */
/* hal_uart.h: EUSART1 (TX1 = RC6, RX1 = RC7), 115200 baud 8N1 (BRG16 = BRGH = 1, n = 86: hal/board/fw_timing.h).
 * Non-blocking: write a byte only when hal_uart_tx_ready(), or from the transmit interrupt's hook; received bytes
 * wait in a ring that the receive interrupt fills (it only stores bytes and flags errors) and the main loop empties
 * with hal_uart_rx_read(). */
#ifndef HAL_UART_H
#define HAL_UART_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* EUSART1 on, transmitter enabled; the receiver off until hal_uart_rx_enable(). */
void hal_uart_init(void);

/* 1 when the transmit register can take a byte now (PIR1.TX1IF), else 0. */
uint8_t hal_uart_tx_ready(void);

/* Queues one byte for transmission. Only call when hal_uart_tx_ready() returned 1, or from hal_uart_tx_isr();
 * never blocks. */
void hal_uart_write(uint8_t byte);

/* The transmit interrupt (PIE1.TX1IE, low priority). While it is enabled, the interrupt vector calls
 * hal_uart_tx_isr(), which the application defines, each time the transmit register can take a byte; the hook
 * writes one byte with hal_uart_write() or, with nothing to send, disables the interrupt. So bytes keep going out
 * at the line's rate while the main loop computes (a polled UART idles through a long pass). */
void hal_uart_tx_irq_enable(void);
/* Disables it; returns 1 if it was enabled, for hal_uart_tx_irq_restore() (a main-loop critical section). */
uint8_t hal_uart_tx_irq_disable(void);
void hal_uart_tx_irq_restore(uint8_t was_enabled);
/* The application's hook (interrupt context). */
void hal_uart_tx_isr(void);

/* Receive ring, bytes (a power of two, at most 128: 8-bit free-running indices). At 115200 baud it holds 11 ms of
 * bytes, more than a main-loop pass. */
#define HAL_UART_RX_RING_BYTES 128u
/* What hal_uart_rx_read() gives for a byte received with a framing error (FERR: its stop bit was 0, e.g. a wrong
 * baud rate): the byte itself is not kept. A command line never holds a NUL. */
#define HAL_UART_RX_GARBLED 0x00u

typedef enum {
    HAL_UART_RX_NONE = 0, /* no byte waiting */
    HAL_UART_RX_BYTE = 1, /* *byte is the next byte received (HAL_UART_RX_GARBLED for a garbled one) */
    HAL_UART_RX_LOST = 2  /* bytes were lost here (the receiver overran, OERR, or the ring was full): *byte unset */
} hal_uart_rx_status_t;

/* The receiver on (RCSTA1.CREN) and its interrupt (PIE1.RC1IE, low priority). */
void hal_uart_rx_enable(void);
/* The next received byte, in order (main loop only). A loss is reported once, after the bytes received before it,
 * as the next read. */
hal_uart_rx_status_t hal_uart_rx_read(uint8_t *byte);

#ifdef __cplusplus
}
#endif

#endif /* HAL_UART_H */
