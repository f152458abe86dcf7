/* SPDX-License-Identifier: MIT */
/* fw_app_cmd.c: the serial commands' shell (fw_app_cmd.h): bytes from the UART's receive ring to the pure parser
 * (fw_cmd.h), its verdict applied, one reply line into the log's ring. */
#include "fw_app_cmd.h"

#include "fw_version.h"
#include "hal_uart.h"

void fw_app_cmd_receive(fw_app_t DR_RAM *app)
{
    uint8_t byte = 0u;
    hal_uart_rx_status_t st;
    while (app->cmd_ready == 0u) {
        st = hal_uart_rx_read(&byte);
        if (st == HAL_UART_RX_NONE) {
            return;
        }
        if (st == HAL_UART_RX_LOST || byte == (uint8_t)HAL_UART_RX_GARBLED) {
            fw_cmd_line_mark_rx_error(&app->cmd_line);
        } else if (fw_cmd_line_push(&app->cmd_line, byte) == FW_CMD_LINE_READY) {
            app->cmd_ready = 1u;
        }
    }
}

/* A set command's calibration put in use: the pose so far is in the old one's counts, so the log starts a new
 * segment from the start pose (a metadata block naming the new calibration), as after the reset button. Sampling
 * goes on: no interval is skipped. */
void fw_app_apply_set(fw_app_t DR_RAM *app)
{
    uint8_t i, k;
    for (i = 0u; i < 2u; ++i) {
        for (k = 0u; k < 4u; ++k) {
            app->cal.m_q24[i][k] = app->cmd.cal.m_q24[i][k];
        }
    }
    fw_app_copy_cal_params(&app->cal_params, &app->cmd.params);
    app->baseline_counts = app->cmd.baseline_counts;
    app->cal_uploaded = 1u;
    app->cal_crc8 = fw_cmd_cal_crc8(&app->cmd.params, app->cmd.baseline_counts);
    dr_slip_config_default(&app->slip_cfg);
    (void)dr_config_init(&app->dr_cfg, app->baseline_counts); /* the parser checked D's range */
    fw_app_reset_pose(app);
}

/* The reply to the parsed command (its work done first); 0 for set and clear, answered by the store once the
 * EEPROM holds them (fw_app_store.c), or a refusal while it is busy. */
static uint8_t fw_app_cmd_execute(fw_app_t DR_RAM *app)
{
    fw_cmd_status_t st;
    switch (app->cmd.verb) {
        case FW_CMD_SET:
        case FW_CMD_CLEAR:
            st = fw_app_store_begin(app);
            if (st != FW_CMD_OK) {
                return fw_cmd_reply_error(app->reply, st);
            }
            return 0u;
        case FW_CMD_GET:
            return fw_cmd_reply_cal(app->reply, app->cal_uploaded, &app->cal_params, app->baseline_counts);
        default:
            return fw_cmd_reply_version(app->reply, FW_VERSION_STRING);
    }
}

void fw_app_cmd_answer(fw_app_t DR_RAM *app)
{
    if (app->reply_len == 0u && app->cmd_ready != 0u) {
        fw_cmd_status_t st = fw_cmd_line_parse(&app->cmd_line, &app->cmd);
        if (st == FW_CMD_OK) {
            app->reply_len = fw_app_cmd_execute(app);
        } else {
            app->reply_len = fw_cmd_reply_error(app->reply, st); /* refused: nothing changed */
        }
        fw_cmd_line_clear(&app->cmd_line);
        app->cmd_ready = 0u;
    }
    if (app->reply_len != 0u && fw_log_text(&app->log, app->reply, app->reply_len) == FW_LOG_OK) {
        app->reply_len = 0u;
    }
}
