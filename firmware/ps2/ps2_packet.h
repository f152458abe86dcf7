/* SPDX-License-Identifier: MIT */
/* ps2_packet.h: pure PS/2 mouse movement-packet decoder and assembler (hardware.md §3
 * "Movement packet", "Resynchronisation").
 *
 *   byte 0 | b7 Y ovf | b6 X ovf | b5 Y sign | b4 X sign | b3 = 1 | b2 M | b1 R | b0 L |
 *   byte 1 | X low 8 bits                (9-bit two's complement with b4: -256..+255)   |
 *   byte 2 | Y low 8 bits                (9-bit two's complement with b5; +Y = away)     |
 *   byte 3 | Z (wheel), 8-bit two's complement  (IntelliMouse, device ID 3 or 4 only)    |
 *
 * Deltas are never clamped. An overflow bit means the mouse lost counts: the packet is decoded
 * as sent and flagged PS2_PKT_X_OVERFLOW / PS2_PKT_Y_OVERFLOW.
 */
#ifndef PS2_PACKET_H
#define PS2_PACKET_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bytes of one packet arrive about 1 ms apart (hardware.md §3); a gap over 5 ms inside a packet
 * means it was cut (Linux psmouse uses 0.5 s; a short limit resynchronises faster). */
#define PS2_PACKET_GAP_US 5000UL

#define PS2_PKT_SYNC_BIT 0x08u
#define PS2_PKT_X_SIGN 0x10u
#define PS2_PKT_Y_SIGN 0x20u
#define PS2_PKT_X_OVF_BIT 0x40u
#define PS2_PKT_Y_OVF_BIT 0x80u

/* Flags of a decoded packet. */
typedef enum {
    PS2_PKT_OK = 0,
    PS2_PKT_X_OVERFLOW = 0x01, /* X overflow bit set: counts lost on X */
    PS2_PKT_Y_OVERFLOW = 0x02  /* Y overflow bit set: counts lost on Y */
} ps2_packet_flag_t;

typedef struct {
    int16_t dx_counts;  /* -256..+255 */
    int16_t dy_counts;  /* -256..+255, +Y = away from the user */
    int8_t dz_counts;   /* wheel, 0 for 3-byte packets */
    uint8_t buttons;    /* b0 left, b1 right, b2 middle */
    uint8_t flags;      /* ps2_packet_flag_t bits */
} ps2_packet_t;

/* *dst = *src, member by member (no struct assignment in on-chip code: SDCC's PIC18 port makes it a memcpy
 * call). */
void ps2_packet_copy(ps2_packet_t *dst, const ps2_packet_t *src);

/* Decodes len (3 or 4) bytes. Returns 0 if byte 0 lacks the sync bit (bit 3), else 1. */
uint8_t ps2_packet_decode(const uint8_t *bytes, uint8_t len, ps2_packet_t *out);

/* Result of pushing one byte into the assembler. */
typedef enum {
    PS2_ASM_MORE = 0,     /* byte stored, packet incomplete */
    PS2_ASM_PACKET = 1,   /* packet complete and decoded into *out */
    PS2_ASM_E_SYNC = 2,   /* byte discarded: it cannot start a packet (bit 3 = 0) */
    PS2_ASM_E_GAP = 3     /* the partial packet was dropped after a gap > PS2_PACKET_GAP_US; this byte
                             was then taken as a new first byte (or discarded if it lacks bit 3) */
} ps2_asm_result_t;

typedef struct {
    uint8_t len;            /* packet length: 3, or 4 for IntelliMouse IDs 3/4 */
    uint8_t count;          /* bytes held */
    uint8_t buf[4];
    uint32_t last_byte_us;
} ps2_assembler_t;

void ps2_asm_init(ps2_assembler_t *a, uint8_t packet_len);
ps2_asm_result_t ps2_asm_push(ps2_assembler_t *a, uint8_t byte, uint32_t now_us, ps2_packet_t *out);
/* Drops a partial packet (after a frame error); returns how many bytes were dropped. */
uint8_t ps2_asm_abort(ps2_assembler_t *a);

#ifdef __cplusplus
}
#endif

#endif /* PS2_PACKET_H */
