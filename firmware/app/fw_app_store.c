/* SPDX-License-Identifier: MIT */
/* fw_app_store.c: the calibration store's shell (fw_app_cmd.h): the 25LC256's slots (fw_calstore.h) read at
 * power-up, and a set or clear written without waiting: one SPI transaction per main-loop pass, in this order:
 *
 *   WREN     1 byte                                 sets the write enable latch
 *   WRITE    3 + FW_CALSTORE_SLOT_BYTES = 41 bytes  the slot into the older slot's page; the cycle starts at /CS rise
 *   RDSR     2 bytes, once per pass                 until WIP = 0 (<= 5 ms), or FW_STORE_WRITE_TIMEOUT_US: failed
 *   READ     41 bytes                               read-back, compared with what was written
 *   answer   the verified slot put in use and acknowledged (or the failure refused): once the reply buffer is free
 *
 * At 2.5 MHz a byte takes 3.2 us, so the longest transaction holds the bus (and the pass) about 131 us; each is
 * whole within one hal_spi_transfer(), so it never overlaps the LCD's (fw_lcd.c). */
#include "fw_app_cmd.h"

#include "hal_spi.h"
#include "hal_time.h"

/* The store's state: one per board, kept here rather than in fw_app_t because the PIC18 build (SDCC) reaches a
 * file's own variable in far fewer instructions than a structure's field through a pointer. fw_app_store_load()
 * sets every field at power-up. */
static fw_store_t g_store;

enum {
    FW_STORE_IDLE = 0,
    FW_STORE_WREN,   /* next: the write enable */
    FW_STORE_WRITE,  /* next: the page write */
    FW_STORE_POLL,   /* the write cycle: RDSR once per pass */
    FW_STORE_VERIFY, /* next: the read-back */
    FW_STORE_ACK,    /* verified: put in use and answer */
    FW_STORE_FAIL    /* failed: refuse */
};

/* One transaction of the whole xfer buffer: instruction, the slot's address, then src's slot (a page write) or
 * zeros (a read: the slot comes back in xfer[3..]). */
static void fw_store_xfer(uint8_t instruction, const uint8_t DR_RAM *src)
{
    const uint16_t addr = fw_calstore_addr(g_store.slot);
    uint8_t DR_RAM *x = g_store.xfer;
    uint8_t i;
    x[0] = instruction;
    x[1] = (uint8_t)(addr >> 8);
    x[2] = (uint8_t)(addr & 0xFFu);
    x += 3;
    for (i = 0u; i < FW_CALSTORE_SLOT_BYTES; ++i) {
        x[i] = src != 0 ? src[i] : 0u;
    }
    hal_spi_transfer((uint8_t)HAL_SPI_EEPROM, g_store.xfer, FW_STORE_XFER_BYTES);
}

/* Reads slot g_store.slot into xfer[3..] and decodes it into app->cmd; returns its status. */
static fw_calstore_status_t fw_store_read_slot(fw_app_t DR_RAM *app, uint16_t DR_RAM *seq, uint8_t DR_RAM *kind)
{
    fw_store_xfer(FW_EE_READ, 0);
    return fw_calstore_decode(&g_store.xfer[3], seq, kind, &app->cmd);
}

/* The decoded slot (app->cmd, kind) into use. */
static void fw_store_use(fw_app_t DR_RAM *app, uint8_t kind)
{
    if (kind == (uint8_t)FW_CALSTORE_KIND_SET) {
        fw_app_apply_set(app);
    } else {
        (void)fw_app_use_default_cal(app); /* its D compiled, so the core takes it (fw_app.c's #error) */
        fw_app_reset_pose(app);
    }
}

void fw_app_store_load(fw_app_t DR_RAM *app)
{
    uint16_t seq[2] = {0u, 0u};
    uint8_t kind = 0u;
    uint8_t valid = 0u;
    uint8_t i;
    g_store.state = FW_STORE_IDLE;
    g_store.writes = 0u;
    g_store.failures = 0u;
    for (i = 0u; i < FW_CALSTORE_SLOTS; ++i) {
        g_store.slot = i;
        if (fw_store_read_slot(app, &seq[i], &kind) == FW_CALSTORE_OK) {
            valid |= (uint8_t)(1u << i);
        }
    }
    g_store.newest = fw_calstore_newest(valid, seq[0], seq[1]);
    g_store.newest_seq = 0u;
    if (g_store.newest != FW_CALSTORE_NONE) {
        g_store.slot = g_store.newest;
        if (fw_store_read_slot(app, &g_store.newest_seq, &kind) == FW_CALSTORE_OK) {
            fw_store_use(app, kind);
        }
    }
}

fw_cmd_status_t fw_app_store_begin(fw_app_t DR_RAM *app)
{
    const uint8_t kind =
        app->cmd.verb == (uint8_t)FW_CMD_SET ? (uint8_t)FW_CALSTORE_KIND_SET : (uint8_t)FW_CALSTORE_KIND_DEFAULT;
    if (g_store.state != FW_STORE_IDLE) {
        return FW_CMD_E_BUSY;
    }
    /* the slot that is not the one in force, with the next sequence number */
    g_store.slot = g_store.newest == 0u ? 1u : 0u;
    g_store.seq = g_store.newest == FW_CALSTORE_NONE ? 1u : (uint16_t)(g_store.newest_seq + 1u);
    g_store.verb = app->cmd.verb;
    fw_calstore_encode(g_store.image, g_store.seq, kind, &app->cmd.params, app->cmd.baseline_counts);
    g_store.state = FW_STORE_WREN;
    return FW_CMD_OK;
}

uint8_t fw_app_store_busy(void)
{
    return g_store.state != FW_STORE_IDLE ? 1u : 0u;
}

uint16_t fw_app_store_writes(void)
{
    return g_store.writes;
}

uint16_t fw_app_store_failures(void)
{
    return g_store.failures;
}

/* The reply and the calibration once the write is over: verified (in use, acknowledged) or failed (refused). */
static void fw_store_finish(fw_app_t DR_RAM *app)
{
    uint16_t seq = 0u;
    uint8_t kind = 0u;
    if (app->reply_len != 0u) {
        return; /* a reply is still waiting for room in the log's ring: the next pass */
    }
    if (g_store.state == FW_STORE_ACK && fw_calstore_decode(g_store.image, &seq, &kind, &app->cmd) == FW_CALSTORE_OK) {
        g_store.newest = g_store.slot;
        g_store.newest_seq = g_store.seq;
        g_store.writes = (uint16_t)(g_store.writes + 1u);
        fw_store_use(app, kind);
        app->reply_len = fw_cmd_reply_changed(app->reply, g_store.verb, app->cal_crc8);
    } else {
        if (g_store.failures != 0xFFFFu) {
            ++g_store.failures;
        }
        app->reply_len = fw_cmd_reply_error(app->reply, FW_CMD_E_EEPROM);
    }
    g_store.state = FW_STORE_IDLE;
}

void fw_app_store_step(fw_app_t DR_RAM *app, uint32_t now_us)
{
    uint8_t i;
    switch (g_store.state) {
        case FW_STORE_WREN:
            g_store.xfer[0] = FW_EE_WREN;
            hal_spi_transfer((uint8_t)HAL_SPI_EEPROM, g_store.xfer, 1u);
            g_store.state = FW_STORE_WRITE;
            break;
        case FW_STORE_WRITE:
            fw_store_xfer(FW_EE_WRITE, g_store.image);
            g_store.since_us = hal_time_us(); /* the cycle started as /CS rose */
            g_store.state = FW_STORE_POLL;
            break;
        case FW_STORE_POLL:
            g_store.xfer[0] = FW_EE_RDSR;
            g_store.xfer[1] = 0u;
            hal_spi_transfer((uint8_t)HAL_SPI_EEPROM, g_store.xfer, 2u);
            if ((g_store.xfer[1] & FW_EE_SR_WIP) == 0u) {
                g_store.state = FW_STORE_VERIFY;
            } else if ((uint32_t)(now_us - g_store.since_us) > FW_STORE_WRITE_TIMEOUT_US) {
                g_store.state = FW_STORE_FAIL;
            }
            break;
        case FW_STORE_VERIFY: {
            const uint8_t DR_RAM *back = &g_store.xfer[3];
            fw_store_xfer(FW_EE_READ, 0);
            g_store.state = FW_STORE_ACK;
            for (i = 0u; i < FW_CALSTORE_SLOT_BYTES; ++i) {
                if (back[i] != g_store.image[i]) {
                    g_store.state = FW_STORE_FAIL;
                }
            }
            break;
        }
        case FW_STORE_ACK:
        case FW_STORE_FAIL:
            fw_store_finish(app);
            break;
        default:
            break;
    }
}
