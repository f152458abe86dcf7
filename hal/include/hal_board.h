/* SPDX-License-Identifier: MIT */
/* hal_board.h: board bring-up (hardware.md §2): PLL to 40 MHz, analog pins made digital (ANCON0/1
 * through WDTCON.ADSHR), interrupt priorities, every peripheral's init, and the watchdog. */
#ifndef HAL_BOARD_H
#define HAL_BOARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Everything, in order: clock (PLLEN), ANCON, LEDs, buttons, time base, PWM, SPI, UART, then the
 * interrupt priorities (IPEN = 1; PS/2 edges INT1/INT2 high, alone; Timer2 and the UART low) and
 * GIEH and GIEL on.
 * The PS/2 driver configures and enables its own INT1/INT2 afterwards. */
void hal_board_init(void);

/* Clears the watchdog (CLRWDT). The watchdog period (config WDTPS) is in docs/firmware.md. */
void hal_board_watchdog_kick(void);

/* Enables the watchdog in software (WDTCON.SWDTEN = 1; config WDTEN = OFF leaves it to software). */
void hal_board_watchdog_enable(void);

#ifdef __cplusplus
}
#endif

#endif /* HAL_BOARD_H */
