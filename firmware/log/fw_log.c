/* SPDX-License-Identifier: MIT */
/* fw_log.c: trace format v1 serial log (contract in fw_log.h). */
#include "fw_log.h"

#include "hal_uart.h"

#define RING_MASK ((uint16_t)(FW_LOG_RING_BYTES - 1u))

typedef char fw_log_ring_is_power_of_two[((FW_LOG_RING_BYTES & (FW_LOG_RING_BYTES - 1u)) == 0u) ? 1 : -1];

/* CRC-8, polynomial x^8 + x^2 + x + 1 (0x07), initial value 0, not reflected (CRC-8/SMBUS: "123456789" gives
 * 0xF4): detects every error of up to 3 bits in a line and every burst of up to 8. One lookup per byte. */
static const uint8_t k_crc8[256] = {
    0x00u, 0x07u, 0x0Eu, 0x09u, 0x1Cu, 0x1Bu, 0x12u, 0x15u, 0x38u, 0x3Fu, 0x36u, 0x31u, 0x24u, 0x23u, 0x2Au, 0x2Du,
    0x70u, 0x77u, 0x7Eu, 0x79u, 0x6Cu, 0x6Bu, 0x62u, 0x65u, 0x48u, 0x4Fu, 0x46u, 0x41u, 0x54u, 0x53u, 0x5Au, 0x5Du,
    0xE0u, 0xE7u, 0xEEu, 0xE9u, 0xFCu, 0xFBu, 0xF2u, 0xF5u, 0xD8u, 0xDFu, 0xD6u, 0xD1u, 0xC4u, 0xC3u, 0xCAu, 0xCDu,
    0x90u, 0x97u, 0x9Eu, 0x99u, 0x8Cu, 0x8Bu, 0x82u, 0x85u, 0xA8u, 0xAFu, 0xA6u, 0xA1u, 0xB4u, 0xB3u, 0xBAu, 0xBDu,
    0xC7u, 0xC0u, 0xC9u, 0xCEu, 0xDBu, 0xDCu, 0xD5u, 0xD2u, 0xFFu, 0xF8u, 0xF1u, 0xF6u, 0xE3u, 0xE4u, 0xEDu, 0xEAu,
    0xB7u, 0xB0u, 0xB9u, 0xBEu, 0xABu, 0xACu, 0xA5u, 0xA2u, 0x8Fu, 0x88u, 0x81u, 0x86u, 0x93u, 0x94u, 0x9Du, 0x9Au,
    0x27u, 0x20u, 0x29u, 0x2Eu, 0x3Bu, 0x3Cu, 0x35u, 0x32u, 0x1Fu, 0x18u, 0x11u, 0x16u, 0x03u, 0x04u, 0x0Du, 0x0Au,
    0x57u, 0x50u, 0x59u, 0x5Eu, 0x4Bu, 0x4Cu, 0x45u, 0x42u, 0x6Fu, 0x68u, 0x61u, 0x66u, 0x73u, 0x74u, 0x7Du, 0x7Au,
    0x89u, 0x8Eu, 0x87u, 0x80u, 0x95u, 0x92u, 0x9Bu, 0x9Cu, 0xB1u, 0xB6u, 0xBFu, 0xB8u, 0xADu, 0xAAu, 0xA3u, 0xA4u,
    0xF9u, 0xFEu, 0xF7u, 0xF0u, 0xE5u, 0xE2u, 0xEBu, 0xECu, 0xC1u, 0xC6u, 0xCFu, 0xC8u, 0xDDu, 0xDAu, 0xD3u, 0xD4u,
    0x69u, 0x6Eu, 0x67u, 0x60u, 0x75u, 0x72u, 0x7Bu, 0x7Cu, 0x51u, 0x56u, 0x5Fu, 0x58u, 0x4Du, 0x4Au, 0x43u, 0x44u,
    0x19u, 0x1Eu, 0x17u, 0x10u, 0x05u, 0x02u, 0x0Bu, 0x0Cu, 0x21u, 0x26u, 0x2Fu, 0x28u, 0x3Du, 0x3Au, 0x33u, 0x34u,
    0x4Eu, 0x49u, 0x40u, 0x47u, 0x52u, 0x55u, 0x5Cu, 0x5Bu, 0x76u, 0x71u, 0x78u, 0x7Fu, 0x6Au, 0x6Du, 0x64u, 0x63u,
    0x3Eu, 0x39u, 0x30u, 0x37u, 0x22u, 0x25u, 0x2Cu, 0x2Bu, 0x06u, 0x01u, 0x08u, 0x0Fu, 0x1Au, 0x1Du, 0x14u, 0x13u,
    0xAEu, 0xA9u, 0xA0u, 0xA7u, 0xB2u, 0xB5u, 0xBCu, 0xBBu, 0x96u, 0x91u, 0x98u, 0x9Fu, 0x8Au, 0x8Du, 0x84u, 0x83u,
    0xDEu, 0xD9u, 0xD0u, 0xD7u, 0xC2u, 0xC5u, 0xCCu, 0xCBu, 0xE6u, 0xE1u, 0xE8u, 0xEFu, 0xFAu, 0xFDu, 0xF4u, 0xF3u};

uint8_t fw_log_crc8(uint8_t crc, const char *s, uint8_t n)
{
    uint8_t i;
    for (i = 0u; i < n; ++i)
        crc = k_crc8[(uint8_t)(crc ^ (uint8_t)s[i])];
    return crc;
}

static const char k_hex[16] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9', 'a', 'b', 'c', 'd', 'e', 'f'};

void fw_log_init(fw_log_t DR_RAM *log)
{
    log->head = 0u;
    log->tail = 0u;
    log->lines_dropped = 0u;
    log->lines_queued = 0u;
}

/* The ring's indices are 16-bit and the transmit interrupt moves tail (fw_log_tx_isr): the main loop reads tail, and
 * writes head, with that interrupt off, so that neither is ever seen half-written. */
uint16_t fw_log_pending(const fw_log_t DR_RAM *log)
{
    uint8_t was = hal_uart_tx_irq_disable();
    uint16_t n = (uint16_t)(log->head - log->tail);
    hal_uart_tx_irq_restore(was);
    return n;
}

/* head = new head (bytes already in the ring), and the transmit interrupt on: it sends them. */
static void publish_head(fw_log_t DR_RAM *log, uint16_t head)
{
    (void)hal_uart_tx_irq_disable();
    log->head = head;
    hal_uart_tx_irq_enable();
}

static uint16_t ring_free(const fw_log_t DR_RAM *log)
{
    return (uint16_t)(FW_LOG_RING_BYTES - fw_log_pending(log));
}

static void ring_put(fw_log_t DR_RAM *log, const char *s, uint16_t n)
{
    uint16_t i;
    uint16_t head = log->head;
    for (i = 0u; i < n; ++i) {
        log->ring[head & RING_MASK] = (uint8_t)s[i];
        head = (uint16_t)(head + 1u);
    }
    publish_head(log, head);
}

/* ring_put and fw_log_crc8 for a line in RAM (a sample line, 100 times a second): a RAM pointer (DR_RAM) costs a
 * few instructions an access on the PIC18, a generic one a call. */
static void ring_put_ram(fw_log_t DR_RAM *log, const char DR_RAM *s, uint8_t n)
{
    uint8_t i;
    uint16_t head = log->head;
    for (i = 0u; i < n; ++i) {
        log->ring[head & RING_MASK] = (uint8_t)s[i];
        head = (uint16_t)(head + 1u);
    }
    publish_head(log, head);
}

static uint8_t crc8_ram(uint8_t crc, const char DR_RAM *s, uint8_t n)
{
    uint8_t i;
    for (i = 0u; i < n; ++i)
        crc = k_crc8[(uint8_t)(crc ^ (uint8_t)s[i])];
    return crc;
}

static uint16_t put_str(char DR_RAM *dst, uint16_t at, const char *s)
{
    while (*s != '\0')
        dst[at++] = *s++;
    return at;
}

void fw_log_put_hex2(char DR_RAM *dst, uint8_t v)
{
    dst[0] = k_hex[v >> 4];
    dst[1] = k_hex[v & 0x0Fu];
}

/* ring_put, and the CRC-8 of the text put, continued from crc (the metadata block's meta_crc8). */
static uint8_t ring_put_crc(fw_log_t DR_RAM *log, const char *s, uint16_t n, uint8_t crc)
{
    ring_put(log, s, n);
    return fw_log_crc8(crc, s, (uint8_t)n);
}

/* One "# key=value\n" line into line[]; returns its length. */
static uint16_t meta_line(char DR_RAM *line, const char *key, uint16_t value)
{
    uint16_t n = put_str(line, 0u, "# ");
    n = put_str(line, n, key);
    line[n++] = '=';
    n = (uint16_t)(n + fw_log_format_u32(&line[n], value));
    line[n++] = '\n';
    return n;
}

/* The largest header block (a 24-character version, 5-digit values, the calibration line, the meta_crc8 line: 253
 * bytes) and a sample
 * line must fit the empty ring, or a segment could never start: the application drops sample lines while a header
 * waits. */
#define FW_LOG_HEADER_MAX_BYTES 253u
typedef char
    fw_log_ring_holds_a_header_and_a_line[(FW_LOG_RING_BYTES >= FW_LOG_HEADER_MAX_BYTES + FW_LOG_LINE_MAX) ? 1 : -1];

static const char k_format_line[] = "# format=dr_trace_v1\n";
static const char k_firmware_key[] = "# firmware=";
/* The block's last metadata line: the CRC-8 of the '#' lines before it, each with its '\n' (docs/trace-format.md
 * "Line checksum"): a garbled value that is still in range (baseline_counts=1680 for 1600) is found. */
static const char k_meta_crc_key[] = "# meta_crc8=";
/* The calibration in use (fw_log_meta_t.calibration): "# calibration=<name> crc8=<xx>\n". */
static const char k_calibration_key[] = "# calibration=";
static const char k_calibration_crc[] = " crc8=";

/* The calibration line into line[] (at most 40 bytes: a name of up to 16 characters); returns its length, 0 without
 * one. */
static uint16_t calibration_line(char DR_RAM *line, const fw_log_meta_t *meta)
{
    uint16_t n;
    uint8_t i;
    if (meta->calibration == 0) {
        return 0u;
    }
    n = put_str(line, 0u, k_calibration_key);
    for (i = 0u; i < 16u && meta->calibration[i] != '\0'; ++i) {
        line[n++] = meta->calibration[i];
    }
    n = put_str(line, n, k_calibration_crc);
    fw_log_put_hex2(&line[n], meta->calibration_crc8);
    n = (uint16_t)(n + 2u);
    line[n++] = '\n';
    return n;
}
static const char k_header_row[] =
    "seq,t_us,left_dx,left_dy,right_dx,right_dy,flags,board_x_q8,board_y_q8,board_heading_bam32,crc8\n";

fw_log_status_t fw_log_header(fw_log_t DR_RAM *log, const fw_log_meta_t *meta)
{
    char line[40];
    uint16_t need;
    uint16_t n;
    const char *version = meta->firmware_version != 0 ? meta->firmware_version : "unknown";
    uint16_t version_len = 0u;
    uint8_t crc;
    /* The block's fixed text alone (each number at least one digit): a ring with less room refuses at once,
     * without formatting the lines to measure them (the main loop retries every pass until it fits). */
    if ((uint16_t)((sizeof k_format_line - 1u) + (sizeof k_firmware_key - 1u) + 1u +
                   (sizeof "# baseline_counts=0\n" - 1u) + (sizeof "# cpi=0\n" - 1u) + (sizeof "# sample_hz=0\n" - 1u) +
                   (sizeof k_meta_crc_key - 1u) + 3u + (sizeof k_header_row - 1u)) > ring_free(log)) {
        return FW_LOG_E_FULL;
    }
    while (version_len < 24u && version[version_len] != '\0')
        ++version_len;
    /* Trailing blanks left out: a reader trims the line before its meta_crc8 check (docs/trace-format.md). */
    while (version_len > 0u && (version[version_len - 1u] == ' ' || version[version_len - 1u] == '\t'))
        --version_len;
    /* Size of the whole block, to write all or nothing. */
    need = (uint16_t)(sizeof k_format_line - 1u);
    need = (uint16_t)(need + (sizeof k_firmware_key - 1u) + version_len + 1u);
    need = (uint16_t)(need + meta_line(line, "baseline_counts", meta->baseline_counts));
    need = (uint16_t)(need + meta_line(line, "cpi", meta->cpi));
    need = (uint16_t)(need + meta_line(line, "sample_hz", meta->sample_hz));
    need = (uint16_t)(need + calibration_line(line, meta));
    need = (uint16_t)(need + (sizeof k_meta_crc_key - 1u) + 3u);
    need = (uint16_t)(need + (sizeof k_header_row - 1u));
    if (need > ring_free(log))
        return FW_LOG_E_FULL;

    crc = ring_put_crc(log, k_format_line, (uint16_t)(sizeof k_format_line - 1u), 0u);
    crc = ring_put_crc(log, k_firmware_key, (uint16_t)(sizeof k_firmware_key - 1u), crc);
    crc = ring_put_crc(log, version, version_len, crc);
    crc = ring_put_crc(log, "\n", 1u, crc);
    n = meta_line(line, "baseline_counts", meta->baseline_counts);
    crc = ring_put_crc(log, line, n, crc);
    n = meta_line(line, "cpi", meta->cpi);
    crc = ring_put_crc(log, line, n, crc);
    n = meta_line(line, "sample_hz", meta->sample_hz);
    crc = ring_put_crc(log, line, n, crc);
    n = calibration_line(line, meta);
    if (n != 0u) {
        crc = ring_put_crc(log, line, n, crc);
    }
    ring_put(log, k_meta_crc_key, (uint16_t)(sizeof k_meta_crc_key - 1u));
    fw_log_put_hex2(line, crc);
    line[2] = '\n';
    ring_put(log, line, 3u);
    ring_put(log, k_header_row, (uint16_t)(sizeof k_header_row - 1u));
    return FW_LOG_OK;
}

fw_log_status_t fw_log_text(fw_log_t DR_RAM *log, const char DR_RAM *text, uint8_t n)
{
    if ((uint16_t)n > ring_free(log))
        return FW_LOG_E_FULL;
    ring_put_ram(log, text, n);
    return FW_LOG_OK;
}

void fw_log_drop_sample(fw_log_t DR_RAM *log)
{
    if (log->lines_dropped != 0xFFFFu)
        ++log->lines_dropped;
}

fw_log_status_t fw_log_sample(fw_log_t DR_RAM *log, const fw_log_sample_t *s)
{
    char line[FW_LOG_LINE_MAX];
    uint8_t n = 0u;
    n = (uint8_t)(n + fw_log_format_u32(&line[n], s->seq));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_u32(&line[n], s->t_us));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_i32(&line[n], s->left_dx));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_i32(&line[n], s->left_dy));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_i32(&line[n], s->right_dx));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_i32(&line[n], s->right_dy));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_u32(&line[n], s->flags));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_i32(&line[n], s->board_x_q8));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_i32(&line[n], s->board_y_q8));
    line[n++] = ',';
    n = (uint8_t)(n + fw_log_format_u32(&line[n], s->board_heading_bam32));
    {
        /* crc8: of the text before its comma, two lowercase hex digits (a line garbled on the serial line). */
        uint8_t crc = crc8_ram(0u, line, n);
        line[n++] = ',';
        fw_log_put_hex2(&line[n], crc);
        n = (uint8_t)(n + 2u);
    }
    line[n++] = '\n';
    if ((uint16_t)n > ring_free(log)) {
        fw_log_drop_sample(log);
        return FW_LOG_DROPPED;
    }
    ring_put_ram(log, line, n);
    ++log->lines_queued;
    return FW_LOG_OK;
}

uint8_t fw_log_drain(fw_log_t DR_RAM *log)
{
    uint8_t sent = 0u;
    uint8_t was = hal_uart_tx_irq_disable();
    while (sent < FW_LOG_DRAIN_MAX_BYTES && log->tail != log->head && hal_uart_tx_ready()) {
        hal_uart_write(log->ring[log->tail & RING_MASK]);
        log->tail = (uint16_t)(log->tail + 1u);
        ++sent;
    }
    hal_uart_tx_irq_restore(was);
    return sent;
}

void fw_log_tx_isr(fw_log_t DR_RAM *log)
{
    uint16_t tail = log->tail;
    if (tail == log->head) {
        (void)hal_uart_tx_irq_disable(); /* nothing left: until publish_head turns it on again */
        return;
    }
    hal_uart_write(log->ring[tail & RING_MASK]);
    log->tail = (uint16_t)(tail + 1u);
}
