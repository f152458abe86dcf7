/* SPDX-License-Identifier: MIT */
/* fw_app_cmd.h: the application's serial-command shell (fw_app_cmd.c) and the calibration steps it shares with
 * fw_app.c. Internal to the application: not a contract for other modules. */
#ifndef FW_APP_CMD_H
#define FW_APP_CMD_H

#include "fw_app.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The compiled-in calibration into app (cal, slip config, parameters, D, unit, name); returns dr_config_init()'s
 * status for its D. The pose and the remainders are left as they are. */
dr_config_status_t fw_app_use_default_cal(fw_app_t DR_RAM *app);
/* Field by field (the SDCC port has no struct assignment). */
void fw_app_copy_cal_params(dr_cal_params_t DR_RAM *dst, const dr_cal_params_t *src);

/* A set command's calibration (app->cmd) put in use (the pose back to the start, a new log segment). */
void fw_app_apply_set(fw_app_t DR_RAM *app);

/* The calibration store (fw_app_store.c). At power-up: the newest valid slot into use (else the default stays),
 * with blocking reads (before the main loop runs). */
void fw_app_store_load(fw_app_t DR_RAM *app);
/* Starts keeping app->cmd (verb FW_CMD_SET or FW_CMD_CLEAR) in the EEPROM; it is put in use and answered once
 * written and verified. Returns FW_CMD_E_BUSY (nothing started) while the previous one is in progress. */
fw_cmd_status_t fw_app_store_begin(fw_app_t DR_RAM *app);
/* One step of a write in progress: at most one SPI transaction (<= FW_STORE_XFER_BYTES bytes); never waits. */
void fw_app_store_step(fw_app_t DR_RAM *app, uint32_t now_us);
/* Nonzero while a write is in progress. */
uint8_t fw_app_store_busy(void);
/* Slots written and verified since power-up (wraps), and writes refused as FW_CMD_E_EEPROM (saturates). */
uint16_t fw_app_store_writes(void);
uint16_t fw_app_store_failures(void);

/* Received bytes into the command line until the ring is empty or a line is whole (every pass; bounded by the
 * ring's 128 bytes). */
void fw_app_cmd_receive(fw_app_t DR_RAM *app);
/* A whole line parsed, executed and answered; or a waiting reply queued once the log's ring has room. A reply
 * that does not fit waits, and no further line is read meanwhile (the receive ring keeps the bytes). */
void fw_app_cmd_answer(fw_app_t DR_RAM *app);

#ifdef __cplusplus
}
#endif

#endif /* FW_APP_CMD_H */
