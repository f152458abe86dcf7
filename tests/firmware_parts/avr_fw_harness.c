/* SPDX-License-Identifier: MIT */
/* avr_fw_harness.c: the firmware's portable parts (LCD driver and pose screen, log formatter, path
 * executor) on an 8-bit AVR with a 16-bit int (avr-gcc -Os), driven over the link of
 * tests/avr/avr_link.h (IN/OUT/MARK registers). The host compares their output with the host
 * build and reads the cycle counter at the MARK writes (tests/firmware_parts/test_avr_fw.cpp).
 * The HAL here is a stub: SPI/UART/PWM writes go to one volatile byte, the UART is always ready. */
#include <stdint.h>
#include <string.h>

#include "avr_fw_link.h"
#include "avr_link_io.h"
#include "dead_reckoning.h"
#include "fw_lcd.h"
#include "fw_lcd_pose.h"
#include "fw_log.h"
#include "fw_path.h"
#include "hal_pwm.h"
#include "hal_spi.h"
#include "hal_uart.h"

/* ---- HAL stub ---- */
static volatile uint8_t g_sink;
void hal_spi_init(void) {}
void hal_spi_write(const uint8_t* bytes, uint8_t count) {
    uint8_t i;
    for (i = 0u; i < count; ++i) g_sink = bytes[i];
}
void hal_spi_expander_reset(uint8_t asserted) { g_sink = asserted; }
void hal_uart_init(void) {}
uint8_t hal_uart_tx_ready(void) { return 1u; }
void hal_uart_write(uint8_t byte) { g_sink = byte; }
void hal_uart_tx_irq_enable(void) {}
uint8_t hal_uart_tx_irq_disable(void) { return 0u; }
void hal_uart_tx_irq_restore(uint8_t was_enabled) { g_sink = was_enabled; }
void hal_pwm_init(void) {}
void hal_pwm_set_duty_permille(hal_pwm_channel_t channel, uint16_t duty_permille) {
    g_sink = (uint8_t)(duty_permille ^ (uint16_t)channel);
}

/* ---- link ---- */
static void mark(void) { link_mark(0u); }

static fw_log_t g_log;
static fw_lcd_t g_lcd;
static fw_path_exec_t g_path;

static void cmd_pose(void) {
    dr_pose_t pose;
    uint8_t flags;
    uint16_t cpi;
    char r0[FW_LCD_COLS];
    char r1[FW_LCD_COLS];
    uint8_t i;
    memset(&pose, 0, sizeof pose);
    pose.x.counts = (int32_t)in_u32();
    pose.x.frac_q16 = in_u16();
    pose.y.counts = (int32_t)in_u32();
    pose.y.frac_q16 = in_u16();
    pose.heading_bam32 = in_u32();
    flags = in_u8();
    cpi = in_u16();
    mark();
    fw_lcd_format_pose(&pose, flags, cpi, r0, r1);
    mark();
    out_u8(DR_AVR_REPLY_OK);
    for (i = 0u; i < FW_LCD_COLS; ++i) out_u8((uint8_t)r0[i]);
    for (i = 0u; i < FW_LCD_COLS; ++i) out_u8((uint8_t)r1[i]);
}

static void cmd_log(void) {
    fw_log_sample_t s;
    uint16_t n;
    s.seq = in_u16();
    s.t_us = in_u32();
    s.left_dx = (int16_t)in_u16();
    s.left_dy = (int16_t)in_u16();
    s.right_dx = (int16_t)in_u16();
    s.right_dy = (int16_t)in_u16();
    s.flags = in_u16();
    s.board_x_q8 = (int32_t)in_u32();
    s.board_y_q8 = (int32_t)in_u32();
    s.board_heading_bam32 = in_u32();
    fw_log_init(&g_log);
    mark();
    (void)fw_log_sample(&g_log, &s);
    mark();
    n = fw_log_pending(&g_log);
    out_u8(DR_AVR_REPLY_OK);
    out_u8((uint8_t)n);
    mark();
    while (fw_log_pending(&g_log) != 0u) (void)fw_log_drain(&g_log); /* drain through the stub UART */
    mark();
    {
        uint16_t i;
        for (i = 0u; i < n; ++i) out_u8(g_log.ring[i]);
    }
}

/* Renders two fixed rows from power-up to idle, one step every step_us; MARK around every step. */
static void cmd_lcd(void) {
    uint16_t step_us = in_u16();
    uint32_t now = 0u;
    uint16_t steps = 0u;
    static const char row0[FW_LCD_COLS] = {'X', ' ', '-', '1', '2', '.', '3', '4',
                                           'Y', ' ', ' ', ' ', '5', '.', '6', '7'};
    static const char row1[FW_LCD_COLS] = {'T', ' ', '1', '2', '3', '.', '4', 'o',
                                           ' ', 'L', '?', 'R', '?', 'C', 'S', '!'};
    fw_lcd_init(&g_lcd, now);
    fw_lcd_set_row(&g_lcd, 0u, row0);
    fw_lcd_set_row(&g_lcd, 1u, row1);
    for (;;) {
        fw_lcd_status_t st;
        mark();
        st = fw_lcd_step(&g_lcd, now);
        mark();
        ++steps;
        if (st == FW_LCD_IDLE || steps == 0xFFFFu) break;
        now += step_us;
    }
    out_u8(DR_AVR_REPLY_OK);
    out_u16(steps);
}

/* Runs the default path with a step every step_us until done; MARK around every step. */
static void cmd_path(void) {
    uint16_t step_us = in_u16();
    uint32_t now = 0u;
    uint32_t steps = 0u;
    fw_path_init(&g_path, &fw_path_table2);
    fw_path_start(&g_path, now);
    while (g_path.state == FW_PATH_RUNNING) {
        now += step_us;
        mark();
        fw_path_step(&g_path, now);
        mark();
        ++steps;
    }
    out_u8(DR_AVR_REPLY_OK);
    out_u16((uint16_t)(g_path.ticks_run & 0xFFFFu));
    out_u16((uint16_t)(g_path.ticks_run >> 16));
}

int main(void) {
    for (;;) {
        uint8_t cmd = in_u8();
        switch (cmd) {
            case DR_AVR_FW_CMD_POSE: cmd_pose(); break;
            case DR_AVR_FW_CMD_LOG: cmd_log(); break;
            case DR_AVR_FW_CMD_LCD: cmd_lcd(); break;
            case DR_AVR_FW_CMD_PATH: cmd_path(); break;
            default:
                if (!link_common_command(cmd)) out_u8(DR_AVR_REPLY_BAD_COMMAND);
                break;
        }
    }
}
