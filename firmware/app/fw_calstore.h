/* SPDX-License-Identifier: MIT */
/* fw_calstore.h: the calibration kept in the board's 25LC256 SPI EEPROM, the pure part: the chip's instruction
 * bytes, the slot format, the newest-slot choice. No hardware header, no SPI call (the shell is fw_app_store.c).
 *
 * 25LC256 (Microchip 25AA256/25LC256 data sheet, DS21822, "Instruction set" and "Status register"): 32 KB, 16-bit
 * addresses, 64-byte pages; a WRITE must not cross a page end (the address wraps to the start of the same page). A
 * write needs the write enable latch (WEL, set by WREN); the self-timed write cycle starts when /CS rises after a
 * whole byte (a rise inside a byte aborts it), takes up to 5 ms (Twc) and clears WEL at its end; meanwhile only RDSR
 * is answered, with WIP = 1.
 *
 * Two slots, each at the start of its own page (slot 0 at 0x0000, slot 1 at 0x0040), FW_CALSTORE_SLOT_BYTES each,
 * numbers little-endian:
 *
 *   byte  0      FW_CALSTORE_FORMAT (0xC1): a blank (0xFF) or foreign page is no slot
 *   bytes 1-2    seq: the write's sequence number (uint16, wraps: serial-number order, fw_calstore_newest)
 *   byte  3      kind: FW_CALSTORE_KIND_SET (the nine fields hold a calibration) or FW_CALSTORE_KIND_DEFAULT (clear:
 *                the compiled-in one; the fields are 0)
 *   bytes 4-35   the nine fields of a set command (fw_cmd.h), in its order: left cpi_x_q8, cpi_y_q8, yaw_bam32,
 *                right cpi_x_q8, cpi_y_q8, yaw_bam32 (uint32 each), unit_cpi (uint16), pair_yaw_bam32 (uint32),
 *                baseline_counts (uint16)
 *   bytes 36-37  CRC-16/CCITT-FALSE of bytes 0-35 (polynomial 0x1021, initial 0xFFFF, not reflected; "123456789"
 *                gives 0x29B1)
 *
 * A write goes to the slot that is not the newest valid one, with the newest's seq + 1, so a power cut at any point
 * of it leaves the newest slot (the calibration in force) as it was. */
#ifndef FW_CALSTORE_H
#define FW_CALSTORE_H

#include <stdint.h>

#include "dr_fixed.h" /* DR_RAM */
#include "fw_cmd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 25LC256 instructions (DS21822, "Instruction set"). */
#define FW_EE_READ 0x03u  /* READ addr_hi addr_lo, then data out for as long as /CS stays low */
#define FW_EE_WRITE 0x02u /* WRITE addr_hi addr_lo data...: into one page */
#define FW_EE_WRDI 0x04u  /* clear WEL */
#define FW_EE_WREN 0x06u  /* set WEL */
#define FW_EE_RDSR 0x05u  /* read the status register */
#define FW_EE_WRSR 0x01u  /* write the status register's nonvolatile bits (BP1, BP0, WPEN) */
/* Status register bits (DS21822, "Read Status Register"). */
#define FW_EE_SR_WIP 0x01u /* a write cycle is in progress */
#define FW_EE_SR_WEL 0x02u /* write enable latch */
#define FW_EE_SR_BP0 0x04u /* block protection, with BP1 (bit 3): none, upper 1/4, 1/2, all */
#define FW_EE_SR_BP1 0x08u
#define FW_EE_SR_WPEN 0x80u /* write-protect pin enable */
#define FW_EE_PAGE_BYTES 64u
#define FW_EE_SIZE_BYTES 32768UL
#define FW_EE_WRITE_CYCLE_MAX_US 5000UL /* Twc */

#define FW_CALSTORE_FORMAT 0xC1u
#define FW_CALSTORE_SLOTS 2u
#define FW_CALSTORE_SLOT_BYTES 38u
#define FW_CALSTORE_NONE 0xFFu /* fw_calstore_newest: no valid slot */

typedef enum {
    FW_CALSTORE_KIND_DEFAULT = 0, /* clear: the compiled-in calibration */
    FW_CALSTORE_KIND_SET = 1      /* an uploaded calibration */
} fw_calstore_kind_t;

typedef enum {
    FW_CALSTORE_OK = 0,
    FW_CALSTORE_E_BLANK = 1,  /* every byte 0xFF: never written (a new chip) */
    FW_CALSTORE_E_FORMAT = 2, /* not FW_CALSTORE_FORMAT, or an unknown kind */
    FW_CALSTORE_E_CRC = 3,    /* the CRC does not match: a write cut short, or a corrupt page */
    FW_CALSTORE_E_RANGE = 4   /* a calibration the core refuses (the set command's ranges) */
} fw_calstore_status_t;

/* The EEPROM address of slot (0 or 1): the start of page slot. */
uint16_t fw_calstore_addr(uint8_t slot);

/* CRC-16/CCITT-FALSE of count bytes. */
uint16_t fw_calstore_crc16(const uint8_t DR_RAM *bytes, uint8_t count);

/* A slot image (FW_CALSTORE_SLOT_BYTES into slot). kind FW_CALSTORE_KIND_SET stores params and baseline_counts;
 * FW_CALSTORE_KIND_DEFAULT stores zeros in their place (params may be 0). */
void fw_calstore_encode(uint8_t DR_RAM *slot, uint16_t seq, uint8_t kind, const dr_cal_params_t DR_RAM *params,
                        uint16_t baseline_counts);

/* Checks a slot image read back. FW_CALSTORE_OK: *seq and *kind are set and, for FW_CALSTORE_KIND_SET, out->params,
 * out->baseline_counts and out->cal (dr_cal_init) hold the calibration, with out->verb = FW_CMD_SET, so it applies
 * exactly as a set command. Any other status: use none of them. */
fw_calstore_status_t fw_calstore_decode(const uint8_t DR_RAM *slot, uint16_t DR_RAM *seq, uint8_t DR_RAM *kind,
                                        fw_cmd_t DR_RAM *out);

/* The newest valid slot: valid_mask bit s set when slot s decoded FW_CALSTORE_OK with sequence number seq_s. With
 * both valid, the one whose seq is ahead in serial-number order (seq1 - seq0 as int16 > 0: slot 1), so the 65535 ->
 * 0 wrap keeps the order; equal numbers give slot 0. Returns 0, 1 or FW_CALSTORE_NONE. */
uint8_t fw_calstore_newest(uint8_t valid_mask, uint16_t seq0, uint16_t seq1);

#ifdef __cplusplus
}
#endif

#endif /* FW_CALSTORE_H */
