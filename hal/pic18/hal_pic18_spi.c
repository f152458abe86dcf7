/* SPDX-License-Identifier: MIT */
/* hal_pic18_spi.c: MSSP1 SPI master to the MCP23S17 and the 25LC256 (hal_spi.h; hardware.md §1/§2).
 * Expander /CS = RA2, EEPROM /CS = RA3, /RESET = RF6, SCK1 = RC3, SDI1 = RC4, SDO1 = RC5.
 * Mode 0,0 (CKP = 0, CKE = 1, SMP = 0) as Microchip's board code; Fosc/16 = 2.5 MHz. */
#include "hal_pic18_cc.h"
#include <stdint.h>

#include "hal_pic18_internal.h"
#include "hal_spi.h"

/* Polls per byte before giving up on a dead MSSP: a byte takes 3.2 us = 32 instruction cycles;
 * 255 polls of a few cycles each is > 100 us, so this only ends a hang. */
#define SPI_POLL_LIMIT 255u

void hal_spi_init(void)
{
    LATAbits.LATA2 = 1; /* expander /CS high */
    LATAbits.LATA3 = 1; /* EEPROM /CS high (idle) */
    LATFbits.LATF6 = 1; /* /RESET released */
    TRISAbits.TRISA2 = 0;
    TRISAbits.TRISA3 = 0;
    TRISFbits.TRISF6 = 0;
    TRISCbits.TRISC3 = 0; /* SCK1 */
    TRISCbits.TRISC5 = 0; /* SDO1 */
    TRISCbits.TRISC4 = 1; /* SDI1 */
    SSP1CON1 = 0x00u;
    SSP1STAT = 0x40u;                               /* CKE = 1 */
    SSP1CON1 = (uint8_t)(0x20u | FW_SPI_SSPM_BITS); /* SSPEN, CKP = 0, SSPM = 0001 (Fosc/16) */
}

/* One byte out on SDO1 and the byte shifted in from SDI1 meanwhile (reading SSP1BUF clears BF). /CS is the
 * caller's. */
static inline uint8_t spi_exchange(uint8_t out)
{
    uint8_t polls = SPI_POLL_LIMIT;
    PIR1bits.SSP1IF = 0;
    SSP1BUF = out;
    while (PIR1bits.SSP1IF == 0u && --polls != 0u) {
    }
    return SSP1BUF;
}

void hal_spi_write(const uint8_t *bytes, uint8_t count)
{
    uint8_t i;
    LATAbits.LATA2 = 0;
    for (i = 0u; i < count; ++i) {
        (void)spi_exchange(bytes[i]);
    }
    LATAbits.LATA2 = 1;
}

void hal_spi_transfer(uint8_t device, uint8_t *buf, uint8_t count)
{
    uint8_t i;
    if (device == (uint8_t)HAL_SPI_EEPROM) {
        LATAbits.LATA3 = 0;
    } else {
        LATAbits.LATA2 = 0;
    }
    for (i = 0u; i < count; ++i) {
        buf[i] = spi_exchange(buf[i]);
    }
    LATAbits.LATA3 = 1;
    LATAbits.LATA2 = 1;
}

void hal_spi_expander_reset(uint8_t asserted)
{
    if (asserted != 0u) {
        LATFbits.LATF6 = 0;
    } else {
        LATFbits.LATF6 = 1;
    }
}
