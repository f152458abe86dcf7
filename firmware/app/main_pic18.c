/* SPDX-License-Identifier: MIT */
/* main_pic18.c: the firmware's entry point on the PIC18F87J11 (built by Makefile.xc8; compiled on the
 * host only by the register-map check). The whole application is fw_app_step(), called as fast as the
 * loop runs; the PS/2 clock edges come in through hal_ps2_edge_isr() from the high-priority vector. */
#include <stdint.h>

#include "fw_app.h"
#include "hal_board.h"
#include "hal_pic18_config.h" /* the configuration words: here, in the file with main() */
#include "hal_ps2_isr.h"
#include "hal_time.h"

static fw_app_t g_app;

/* High-priority interrupt context (INT1 = left mouse clock, INT2 = right): shifts one bit, the Data level the
 * vector latched at its entry, stamped with the time the vector read right after it. */
void hal_ps2_edge_isr(uint8_t port, uint8_t data_bit, uint32_t t_us)
{
    fw_app_ps2_edge(&g_app, port, data_bit, t_us);
}

int main(void)
{
    hal_board_init();
    fw_app_init(&g_app, hal_time_us());
    hal_board_watchdog_enable();
    for (;;) {
        fw_app_step(&g_app, hal_time_us());
        hal_board_watchdog_kick();
    }
}
