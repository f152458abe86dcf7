/* SPDX-License-Identifier: MIT */
/* avr_link_io.h: the AVR side of the byte link (avr_link.h), shared by every AVR harness: the IN/OUT/MARK
 * registers, little-endian reads and writes, and the commands every harness answers ('E', 'I', 'Q').
 * AVR only (avr-gcc, C99). */
#ifndef DR_AVR_LINK_IO_H
#define DR_AVR_LINK_IO_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "avr_link.h"

/* The link registers, by the data-space addresses the host hooks (GPIOR0..2). */
#define LINK_MARK _SFR_MEM8(DR_AVR_ADDR_MARK)
#define LINK_IN _SFR_MEM8(DR_AVR_ADDR_IN)
#define LINK_OUT _SFR_MEM8(DR_AVR_ADDR_OUT)

static inline uint8_t in_u8(void) { return LINK_IN; }

static inline uint16_t in_u16(void) {
    uint16_t lo = in_u8();
    uint16_t hi = in_u8();
    return (uint16_t)(lo | (uint16_t)(hi << 8));
}

static inline uint32_t in_u32(void) {
    uint32_t lo = in_u16();
    uint32_t hi = in_u16();
    return lo | (hi << 16);
}

static inline void out_u8(uint8_t v) { LINK_OUT = v; }

static inline void out_u16(uint16_t v) {
    out_u8((uint8_t)(v & 0xFFu));
    out_u8((uint8_t)(v >> 8));
}

static inline void out_u32(uint32_t v) {
    out_u16((uint16_t)(v & 0xFFFFu));
    out_u16((uint16_t)(v >> 16));
}

/* One MARK write: the host records simavr's cycle counter (value is the harness's label for it). */
static inline void link_mark(uint8_t value) { LINK_MARK = value; }

/* Answers the commands every harness has (avr_link.h): 'E' two marks with nothing between, 'I' the sizes that
 * prove an 8-bit build, 'Q' stop. Returns 0 for any other command, which the caller answers. */
static inline uint8_t link_common_command(uint8_t cmd) {
    switch (cmd) {
        case DR_AVR_CMD_EMPTY_MARKS:
            link_mark(0u);
            link_mark(0u);
            out_u8(DR_AVR_REPLY_OK);
            return 1u;
        case DR_AVR_CMD_INFO:
            out_u8(DR_AVR_REPLY_OK);
            out_u8((uint8_t)sizeof(int));
            out_u8((uint8_t)sizeof(long));
            out_u8((uint8_t)sizeof(void*));
            return 1u;
        case DR_AVR_CMD_QUIT:
            out_u8(DR_AVR_REPLY_OK);
            cli();
            sleep_enable();
            sleep_cpu(); /* interrupts off: simavr ends the run (cpu_Done) */
            return 1u;
        default: return 0u;
    }
}

#endif /* DR_AVR_LINK_IO_H */
