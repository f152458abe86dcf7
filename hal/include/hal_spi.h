/* SPDX-License-Identifier: MIT */
/* hal_spi.h: MSSP1 SPI, shared by the LCD's MCP23S17 expander (/CS = RA2) and the 25LC256 EEPROM (/CS = RA3)
 * (hardware.md §1: SCK1 = RC3, SDO1 = RC5 -> SI of both, SDI1 = RC4 <- the EEPROM's SO; expander /RESET = RF6).
 * Every call is one whole transaction (/CS low ... /CS high), so two devices' transactions never overlap: the main
 * loop makes them one after the other. */
#ifndef HAL_SPI_H
#define HAL_SPI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The chip selects of the bus. */
typedef enum {
    HAL_SPI_EXPANDER = 0, /* MCP23S17 of the LCD, /CS = RA2 */
    HAL_SPI_EEPROM = 1    /* 25LC256, /CS = RA3 */
} hal_spi_device_t;

/* Longest hal_spi_transfer(): a 25LC256 page write of a 64-byte page (instruction, 2 address bytes, data). */
#define HAL_SPI_TRANSFER_MAX 67u

/* MSSP1 as SPI master, mode 0,0 at FW_SPI_CLOCK_HZ; both /CS and /RESET outputs high (idle). */
void hal_spi_init(void);

/* One write-only transaction to the expander: /CS (RA2) low, count bytes out, /CS high. Blocks for the transfer
 * only: count * FW_SPI_BYTE_NS (3.2 us per byte at 2.5 MHz) plus a few instructions; count <= 8. */
void hal_spi_write(const uint8_t *bytes, uint8_t count);

/* One full-duplex transaction on device (hal_spi_device_t): its /CS low, each of the count bytes of buf sent and
 * replaced by the byte received meanwhile (SDI1), /CS high. Blocks for count * FW_SPI_BYTE_NS plus a few instructions
 * per byte; 1 <= count <= HAL_SPI_TRANSFER_MAX. A device that does not drive SO leaves what the pin floats to. */
void hal_spi_transfer(uint8_t device, uint8_t *buf, uint8_t count);

/* Drives the expander's /RESET: asserted != 0 pulls RF6 low (reset), 0 releases it (high). */
void hal_spi_expander_reset(uint8_t asserted);

#ifdef __cplusplus
}
#endif

#endif /* HAL_SPI_H */
