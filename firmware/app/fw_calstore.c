/* SPDX-License-Identifier: MIT */
/* fw_calstore.c: the EEPROM calibration slots (contract and format in fw_calstore.h). */
#include "fw_calstore.h"

#define FIELDS_AT 4u /* bytes 4-35: the nine set fields */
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

/* Bytes of each of the nine set fields in a slot: uint32, but unit_cpi and D uint16. */
static const uint8_t k_field_bytes[FW_CMD_SET_FIELDS] = {4u, 4u, 4u, 4u, 4u, 4u, 2u, 4u, 2u};

void fw_calstore_encode(uint8_t DR_RAM *slot, uint16_t seq, uint8_t kind, const dr_cal_params_t *params,
                        uint16_t baseline_counts)
{
    uint32_t v[FW_CMD_SET_FIELDS];
    uint8_t f, b;
    uint8_t at = FIELDS_AT;
    uint16_t crc;
    slot[0] = FW_CALSTORE_FORMAT;
    slot[1] = (uint8_t)(seq & 0xFFu);
    slot[2] = (uint8_t)(seq >> 8);
    slot[3] = kind;
    for (f = 0u; f < FW_CMD_SET_FIELDS; ++f) {
        v[f] = 0u; /* a clear record's fields */
    }
    if (kind == (uint8_t)FW_CALSTORE_KIND_SET) {
        fw_cmd_fields_of(params, baseline_counts, v);
    }
    for (f = 0u; f < FW_CMD_SET_FIELDS; ++f) {
        uint32_t x = v[f];
        for (b = 0u; b < k_field_bytes[f]; ++b) {
            slot[at++] = (uint8_t)(x & 0xFFu);
            x >>= 8;
        }
    }
    crc = fw_calstore_crc16(slot, CRC_AT);
    slot[CRC_AT] = (uint8_t)(crc & 0xFFu);
    slot[CRC_AT + 1u] = (uint8_t)(crc >> 8);
}

fw_calstore_status_t fw_calstore_decode(const uint8_t DR_RAM *slot, uint16_t DR_RAM *seq, uint8_t DR_RAM *kind,
                                        fw_cmd_t DR_RAM *out)
{
    uint32_t v[FW_CMD_SET_FIELDS];
    uint8_t f, b;
    uint8_t at = FIELDS_AT;
    uint8_t blank = 0xFFu;
    uint16_t crc = slot[CRC_AT + 1u];
    crc = (uint16_t)(crc << 8) | slot[CRC_AT];
    for (f = 0u; f < FW_CALSTORE_SLOT_BYTES; ++f) {
        blank &= slot[f];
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
        for (f = 0u; f < FW_CMD_SET_FIELDS; ++f) {
            uint32_t x = 0u;
            at = (uint8_t)(at + k_field_bytes[f]);
            for (b = 1u; b <= k_field_bytes[f]; ++b) {
                x = (x << 8) | slot[at - b];
            }
            v[f] = x;
        }
        if (fw_cmd_set_from_fields(v, out) != FW_CMD_OK) { /* the set command's checks */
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
