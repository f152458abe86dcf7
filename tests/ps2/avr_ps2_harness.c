/* SPDX-License-Identifier: MIT */
/* avr_ps2_harness.c: the PS/2 frame and packet decoders on an 8-bit MCU with 16-bit int (avr-gcc -Os,
 * ATmega1284P in simavr), driven over tests/avr's byte link, so the host can check them bit for bit
 * against its own build and count the cycles of one ISR edge step. Commands (each answers OK first):
 *   'r'                          ps2_rx_init
 *   'R' u8 data, u32 now_us      ps2_rx_falling_edge(now_us mod 2^16) -> u8 result, u8 byte (MARK around)
 *   'T' u8 byte, u32 release_us  ps2_tx_begin
 *   't' u8 data, u32 now_us      ps2_tx_falling_edge(now_us mod 2^16) -> u8 result, u8 level (MARK around)
 *   'D' u8 b0, b1, b2            ps2_packet_decode  -> u8 sync, i16 dx, i16 dy, u8 flags, u8 buttons
 *   'E', 'I', 'Q'                 the link's common commands (avr_link_io.h) */
#include <stdint.h>

#include "avr_link_io.h"
#include "ps2_frame.h"
#include "ps2_packet.h"

static ps2_rx_t rx;
static ps2_tx_t tx;

static void out_i16(int16_t v) {
    uint16_t u = (uint16_t)v;
    out_u8((uint8_t)(u & 0xFFu));
    out_u8((uint8_t)(u >> 8));
}

int main(void) {
    ps2_rx_init(&rx);
    ps2_tx_begin(&tx, 0u, 0u);
    for (;;) {
        uint8_t cmd = in_u8();
        if (cmd == (uint8_t)'r') {
            ps2_rx_init(&rx);
            out_u8(DR_AVR_REPLY_OK);
        } else if (cmd == (uint8_t)'R') {
            uint8_t data = in_u8();
            uint32_t now = in_u32();
            uint8_t byte = 0u;
            ps2_rx_result_t r;
            link_mark(1u);
            r = ps2_rx_falling_edge(&rx, data, (uint16_t)now, &byte);
            link_mark(2u);
            out_u8(DR_AVR_REPLY_OK);
            out_u8((uint8_t)r);
            out_u8(byte);
        } else if (cmd == (uint8_t)'T') {
            uint8_t byte = in_u8();
            uint32_t t = in_u32();
            ps2_tx_begin(&tx, byte, t);
            out_u8(DR_AVR_REPLY_OK);
        } else if (cmd == (uint8_t)'t') {
            uint8_t data = in_u8();
            uint32_t now = in_u32();
            uint8_t level = 0u;
            ps2_tx_result_t r;
            link_mark(1u);
            r = ps2_tx_falling_edge(&tx, data, (uint16_t)now, &level);
            link_mark(2u);
            out_u8(DR_AVR_REPLY_OK);
            out_u8((uint8_t)r);
            out_u8(level);
        } else if (cmd == (uint8_t)'D') {
            uint8_t b[3];
            ps2_packet_t p;
            uint8_t sync;
            b[0] = in_u8();
            b[1] = in_u8();
            b[2] = in_u8();
            sync = ps2_packet_decode(b, 3u, &p);
            out_u8(DR_AVR_REPLY_OK);
            out_u8(sync);
            out_i16(p.dx_counts);
            out_i16(p.dy_counts);
            out_u8(p.flags);
            out_u8(p.buttons);
        } else if (!link_common_command(cmd)) {
            out_u8(DR_AVR_REPLY_BAD_COMMAND);
        }
    }
}
