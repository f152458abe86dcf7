/* SPDX-License-Identifier: MIT */
/* fw_cmd.h (in log/: the serial link both ways): the board's serial command protocol (docs/serial-protocol.md), pure: no hardware header, no UART call.
 *
 *   host -> board, one line each, '\n' ends it ('\r' before it is ignored):
 *     !version,<crc8>
 *     !get,<crc8>
 *     !clear,<crc8>
 *     !set,<l_cpi_x_q8>,<l_cpi_y_q8>,<l_yaw_bam32>,<r_cpi_x_q8>,<r_cpi_y_q8>,<r_yaw_bam32>,<unit_cpi>,
 *          <pair_yaw_bam32>,<baseline_counts>,<crc8>
 *   board -> host, one line per command, a '#' comment without '=' (a trace reader skips it):
 *     #>ok,version,<firmware>,<crc8>
 *     #>ok,cal,<default|uploaded>,<the nine set fields>,<cal_crc8>,<crc8>
 *     #>ok,set,<cal_crc8>,<crc8>        #>ok,clear,<cal_crc8>,<crc8>
 *     #>err,<reason>,<crc8>             reason: fw_cmd_reason()
 *
 * crc8 is the log's CRC-8 (fw_log_crc8: polynomial 0x07, CRC-8/SMBUS) of the line's text before its last comma,
 * two lowercase hex digits, as on a log row. cal_crc8 is the same CRC-8 of the nine set fields as the board prints
 * them in its get reply (decimal, comma-separated): the calibration's name in the log's metadata block. Numbers are
 * unsigned decimal without sign, blanks or leading '+', at most 10 digits.
 *
 * Contract: fw_cmd_line_push() collects a line from received bytes (main loop, bounded work per byte);
 * fw_cmd_line_parse() checks it whole: a line refused by any check changes nothing and yields one error reply.
 */
#ifndef FW_CMD_H
#define FW_CMD_H

#include <stdint.h>

#include "dr_calib.h"
#include "dr_fixed.h" /* DR_RAM */

#ifdef __cplusplus
extern "C" {
#endif

/* Longest command line, '\n' and '\r' excluded: "!set," + 9 fields of up to 10 digits + 9 commas + 2 hex digits is
 * 106 characters. */
#define FW_CMD_LINE_MAX 112u
/* Longest reply line, '\n' included: "#>ok,cal,uploaded," + 9 * 11 + "xx," + "xx\n". */
#define FW_CMD_REPLY_MAX 128u
/* Fields of a set command between the verb and the crc8. */
#define FW_CMD_SET_FIELDS 9u

typedef enum {
    FW_CMD_VERSION = 0, /* report the firmware's version */
    FW_CMD_GET = 1,     /* read the calibration in use back */
    FW_CMD_SET = 2,     /* use this calibration */
    FW_CMD_CLEAR = 3    /* back to the compiled-in default */
} fw_cmd_verb_t;

/* Result of a check; every value but FW_CMD_OK is refused with "#>err,<fw_cmd_reason()>". */
typedef enum {
    FW_CMD_OK = 0,
    FW_CMD_E_CRC = 1,    /* the crc8 field does not match the text before it */
    FW_CMD_E_SYNTAX = 2, /* no '!', an empty field, a character that is not a digit, a crc8 not 2 hex digits */
    FW_CMD_E_VERB = 3,   /* an unknown verb */
    FW_CMD_E_FIELDS = 4, /* the wrong number of fields for the verb (a truncated or padded command) */
    FW_CMD_E_RANGE = 5,  /* a number over 2^32 - 1, or a calibration the core refuses (dr_cal_init, D range) */
    FW_CMD_E_LONG = 6,   /* the line is longer than FW_CMD_LINE_MAX */
    FW_CMD_E_RX = 7,     /* a byte of the line was lost (receiver overrun, ring full) or garbled (framing error) */
    FW_CMD_E_BUSY = 8,   /* set or clear while the previous one is still being written to the EEPROM (fw_app_store.c) */
    FW_CMD_E_EEPROM = 9  /* set or clear not kept: the EEPROM write or its read-back failed; nothing changed */
} fw_cmd_status_t;

/* A command that passed every check. For FW_CMD_SET, cal is dr_cal_init(params) (so applying it cannot fail). */
typedef struct {
    uint8_t verb; /* fw_cmd_verb_t */
    dr_cal_params_t params;
    uint16_t baseline_counts; /* D in calibrated counts, [DR_BASELINE_MIN_COUNTS, DR_BASELINE_MAX_COUNTS] */
    dr_cal_t cal;
} fw_cmd_t;

/* Line assembly state (main loop only). */
#define FW_CMD_LINE_TOO_LONG 0x01u /* bytes were cut: the line is refused with FW_CMD_E_LONG */
#define FW_CMD_LINE_RX_ERROR 0x02u /* a byte was lost or garbled: refused with FW_CMD_E_RX */
typedef struct {
    char text[FW_CMD_LINE_MAX];
    uint8_t len;   /* characters in text */
    uint8_t flags; /* FW_CMD_LINE_* */
} fw_cmd_line_t;

typedef enum {
    FW_CMD_LINE_MORE = 0, /* the line goes on (or a blank line ended: nothing to answer) */
    FW_CMD_LINE_READY = 1 /* '\n' ended a non-empty line: parse it, then fw_cmd_line_clear() */
} fw_cmd_line_status_t;

void fw_cmd_line_clear(fw_cmd_line_t DR_RAM *lb);
/* One received byte. '\r' is skipped; a line of nothing but '\r' and with no error is no command. */
fw_cmd_line_status_t fw_cmd_line_push(fw_cmd_line_t DR_RAM *lb, uint8_t byte);
/* The receiver lost or garbled a byte of the line being collected (the HAL's error flags). */
void fw_cmd_line_mark_rx_error(fw_cmd_line_t DR_RAM *lb);
/* Checks the collected line. out is the caller's scratch: with FW_CMD_OK it holds the command; otherwise its verb
 * is left as it was and the rest may hold a refused set command's fields (use none of it). */
fw_cmd_status_t fw_cmd_line_parse(const fw_cmd_line_t DR_RAM *lb, fw_cmd_t DR_RAM *out);

/* The reason word of an error reply ("crc", "syntax", "verb", "fields", "range", "long", "rx", "busy", "eeprom"). */
const char *fw_cmd_reason(fw_cmd_status_t st);

/* Replies, each a whole line with its '\n' into dst (FW_CMD_REPLY_MAX bytes); return its length. */
uint8_t fw_cmd_reply_error(char DR_RAM *dst, fw_cmd_status_t st);
uint8_t fw_cmd_reply_version(char DR_RAM *dst, const char *version);
/* verb FW_CMD_SET or FW_CMD_CLEAR: "#>ok,set,<cal_crc8>" / "#>ok,clear,<cal_crc8>". */
uint8_t fw_cmd_reply_changed(char DR_RAM *dst, uint8_t verb, uint8_t cal_crc8);
/* "#>ok,cal,<uploaded|default>,<fields>,<cal_crc8>". */
uint8_t fw_cmd_reply_cal(char DR_RAM *dst, uint8_t uploaded, const dr_cal_params_t *params, uint16_t baseline_counts);

/* cal_crc8 of a calibration (the header comment). */
uint8_t fw_cmd_cal_crc8(const dr_cal_params_t *params, uint16_t baseline_counts);

#ifdef __cplusplus
}
#endif

#endif /* FW_CMD_H */
