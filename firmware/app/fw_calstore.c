/* SPDX-License-Identifier: MIT */
/* fw_calstore.c: the EEPROM calibration slots (contract and format in fw_calstore.h). */
#include "fw_calstore.h"

#include <stddef.h>

#include "dead_reckoning.h" /* DR_BASELINE_MIN_COUNTS */

/* D is stored in 16 bits and checked against the minimum only: its maximum is uint16's. */
#if DR_BASELINE_MAX_COUNTS != 65535u
#error "fw_calstore_decode checks D against DR_BASELINE_MIN_COUNTS only"
#endif

#define FIELDS_AT 4u /* bytes 4-35: the nine set fields */
#define D_AT 34u     /* bytes 34-35: the ninth, D */
#define CRC_AT 36u   /* bytes 36-37: the CRC of bytes 0-35 */

uint16_t fw_calstore_addr(uint8_t slot)
{
    return (uint16_t)((uint16_t)slot * FW_EE_PAGE_BYTES);
}

uint16_t fw_calstore_crc16(const uint8_t DR_RAM *bytes, uint8_t count)
{
    uint16_t crc = 0xFFFFu;
    uint8_t i, b;
    for (i = 0u; i < count; ++i) {
        crc ^= (uint16_t)((uint16_t)bytes[i] << 8);
        for (b = 0u; b < 8u; ++b) {
            if ((crc & 0x8000u) != 0u) {
                crc = (uint16_t)((uint16_t)(crc << 1) ^ 0x1021u);
            } else {
                crc = (uint16_t)(crc << 1);
            }
        }
    }
    return crc;
}

/* The first eight set fields in a dr_cal_params_t: where each is and its bytes (D, the ninth, is apart). A slot
 * holds each one's bytes in memory order, which is little-endian on the PIC18 and on the host (the format in
 * fw_calstore.h; tests/firmware_parts/test_calstore.cpp checks the bytes): copying bytes keeps this code small on
 * the PIC18, where shifting 32-bit numbers costs. */
#define M0 offsetof(dr_cal_params_t, mouse)
#define M1 (M0 + sizeof(dr_cal_mouse_params_t))
#define CX offsetof(dr_cal_mouse_params_t, cpi_x_q8)
#define CY offsetof(dr_cal_mouse_params_t, cpi_y_q8)
#define YAW offsetof(dr_cal_mouse_params_t, yaw_bam32)
#define PARAM_FIELDS 8u
static const uint8_t k_field_at[PARAM_FIELDS] = {(uint8_t)(M0 + CX),
                                                 (uint8_t)(M0 + CY),
                                                 (uint8_t)(M0 + YAW),
                                                 (uint8_t)(M1 + CX),
                                                 (uint8_t)(M1 + CY),
                                                 (uint8_t)(M1 + YAW),
                                                 (uint8_t)offsetof(dr_cal_params_t, unit_cpi),
                                                 (uint8_t)offsetof(dr_cal_params_t, pair_yaw_bam32)};
static const uint8_t k_field_bytes[PARAM_FIELDS] = {4u, 4u, 4u, 4u, 4u, 4u, 2u, 4u};

/* The eight fields between slot[FIELDS_AT..] and the bytes of a dr_cal_params_t: into the slot when to_slot != 0,
 * out of it otherwise (slot is then only read). */
static void copy_fields(uint8_t DR_RAM *slot, uint8_t DR_RAM *params, uint8_t to_slot)
{
    uint8_t f, b;
    uint8_t DR_RAM *at = &slot[FIELDS_AT];
    for (f = 0u; f < PARAM_FIELDS; ++f) {
        uint8_t DR_RAM *q = &params[k_field_at[f]];
        for (b = k_field_bytes[f]; b != 0u; --b) {
            if (to_slot != 0u) {
                *at = *q;
            } else {
                *q = *at;
            }
            ++at;
            ++q;
        }
    }
}

void fw_calstore_encode(uint8_t DR_RAM *slot, uint16_t seq, uint8_t kind, const dr_cal_params_t DR_RAM *params,
                        uint16_t baseline_counts)
{
    uint8_t i;
    uint16_t crc;
    slot[0] = FW_CALSTORE_FORMAT;
    slot[1] = (uint8_t)(seq & 0xFFu);
    slot[2] = (uint8_t)(seq >> 8);
    slot[3] = kind;
    if (kind == (uint8_t)FW_CALSTORE_KIND_SET) {
        copy_fields(slot, (uint8_t DR_RAM *)params, 1u); /* only read: to_slot */
    } else {
        for (i = FIELDS_AT; i < D_AT; ++i) {
            slot[i] = 0u; /* a clear record: every field 0 */
        }
        baseline_counts = 0u;
    }
    slot[D_AT] = (uint8_t)(baseline_counts & 0xFFu);
    slot[D_AT + 1u] = (uint8_t)(baseline_counts >> 8);
    crc = fw_calstore_crc16(slot, CRC_AT);
    slot[CRC_AT] = (uint8_t)(crc & 0xFFu);
    slot[CRC_AT + 1u] = (uint8_t)(crc >> 8);
}

fw_calstore_status_t fw_calstore_decode(const uint8_t DR_RAM *slot, uint16_t DR_RAM *seq, uint8_t DR_RAM *kind,
                                        fw_cmd_t DR_RAM *out)
{
    uint8_t i;
    uint8_t blank = 0xFFu;
    uint16_t crc = slot[CRC_AT + 1u];
    crc = (uint16_t)(crc << 8) | slot[CRC_AT];
    for (i = 0u; i < FW_CALSTORE_SLOT_BYTES; ++i) {
        blank &= slot[i];
    }
    if (blank == 0xFFu) {
        return FW_CALSTORE_E_BLANK;
    }
    if (slot[0] != FW_CALSTORE_FORMAT || slot[3] > (uint8_t)FW_CALSTORE_KIND_SET) {
        return FW_CALSTORE_E_FORMAT;
    }
    if (fw_calstore_crc16(slot, CRC_AT) != crc) {
        return FW_CALSTORE_E_CRC;
    }
    if (slot[3] == (uint8_t)FW_CALSTORE_KIND_SET) {
        copy_fields((uint8_t DR_RAM *)slot, (uint8_t DR_RAM *)&out->params, 0u); /* slot only read */
        out->baseline_counts = slot[D_AT + 1u];
        out->baseline_counts = (uint16_t)(out->baseline_counts << 8) | slot[D_AT];
        /* the set command's checks (fw_cmd.c): D's range (its maximum is uint16's), then the core's own */
        if (out->baseline_counts < DR_BASELINE_MIN_COUNTS || dr_cal_init(&out->cal, &out->params) != DR_CAL_OK) {
            return FW_CALSTORE_E_RANGE;
        }
        out->verb = (uint8_t)FW_CMD_SET;
    }
    *seq = slot[2];
    *seq = (uint16_t)(*seq << 8) | slot[1];
    *kind = slot[3];
    return FW_CALSTORE_OK;
}

uint8_t fw_calstore_newest(uint8_t valid_mask, uint16_t seq0, uint16_t seq1)
{
    if ((valid_mask & 3u) == 3u) {
        return (int16_t)(uint16_t)(seq1 - seq0) > 0 ? 1u : 0u;
    }
    if ((valid_mask & 1u) != 0u) {
        return 0u;
    }
    return (valid_mask & 2u) != 0u ? 1u : FW_CALSTORE_NONE;
}
