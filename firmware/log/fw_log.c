/* SPDX-License-Identifier: MIT */
/* fw_log.c: trace format v1 serial log (contract in fw_log.h). */
#include "fw_log.h"

#include "hal_uart.h"

#define RING_MASK ((uint16_t)(FW_LOG_RING_BYTES - 1u))

typedef char fw_log_ring_is_power_of_two[((FW_LOG_RING_BYTES & (FW_LOG_RING_BYTES - 1u)) == 0u) ? 1 : -1];

static const uint32_t k_pow10[10] = {
    1000000000UL, 100000000UL, 10000000UL, 1000000UL, 100000UL, 10000UL, 1000UL, 100UL, 10UL, 1UL};

uint8_t fw_log_format_u32(char *dst, uint32_t value) {
    uint8_t n = 0u;
    uint8_t i;
    for (i = 0u; i < 10u; ++i) {
        char digit = '0';
        while (value >= k_pow10[i]) { /* at most 9 times: value < 10 * k_pow10[i] here */
            value -= k_pow10[i];
            ++digit;
        }
        if (digit != '0' || n != 0u || i == 9u) dst[n++] = digit;
    }
    return n;
}

uint8_t fw_log_format_i32(char *dst, int32_t value) {
    if (value < 0) {
        dst[0] = '-';
        return (uint8_t)(1u + fw_log_format_u32(&dst[1], (uint32_t)(-(value + 1)) + (uint32_t)1u));
    }
    return fw_log_format_u32(dst, (uint32_t)value);
}

void fw_log_init(fw_log_t *log) {
    log->head = 0u;
    log->tail = 0u;
    log->lines_dropped = 0u;
    log->lines_queued = 0u;
}

uint16_t fw_log_pending(const fw_log_t *log) { return (uint16_t)(log->head - log->tail); }

static uint16_t ring_free(const fw_log_t *log) {
    return (uint16_t)(FW_LOG_RING_BYTES - fw_log_pending(log));
}

static void ring_put(fw_log_t *log, const char *s, uint16_t n) {
    uint16_t i;
    for (i = 0u; i < n; ++i) {
        log->ring[log->head & RING_MASK] = (uint8_t)s[i];
        log->head = (uint16_t)(log->head + 1u);
    }
}

static uint16_t put_str(char *dst, uint16_t at, const char *s) {
    while (*s != '\0') dst[at++] = *s++;
    return at;
}

/* One "# key=value\n" line into line[]; returns its length. */
static uint16_t meta_line(char *line, const char *key, uint16_t value) {
    uint16_t n = put_str(line, 0u, "# ");
    n = put_str(line, n, key);
    line[n++] = '=';
    n = (uint16_t)(n + fw_log_format_u32(&line[n], value));
    line[n++] = '\n';
    return n;
}

/* The largest header block (a 24-character version, 5-digit values: 202 bytes) and a sample line must fit the
 * empty ring, or a segment could never start: the application drops sample lines while a header waits. */
#define FW_LOG_HEADER_MAX_BYTES 202u
typedef char fw_log_ring_holds_a_header_and_a_line[(FW_LOG_RING_BYTES >= FW_LOG_HEADER_MAX_BYTES + FW_LOG_LINE_MAX) ? 1 : -1];

static const char k_format_line[] = "# format=dr_trace_v1\n";
static const char k_firmware_key[] = "# firmware=";
static const char k_header_row[] =
    "seq,t_us,left_dx,left_dy,right_dx,right_dy,flags,board_x_q8,board_y_q8,board_heading_bam32\n";

fw_log_status_t fw_log_header(fw_log_t *log, const fw_log_meta_t *meta) {
    char line[40];
    uint16_t need;
    uint16_t n;
    const char *version = meta->firmware_version != 0 ? meta->firmware_version : "unknown";
    uint16_t version_len = 0u;
    /* The block's fixed text alone (each number at least one digit): a ring with less room refuses at once,
     * without formatting the lines to measure them (the main loop retries every pass until it fits). */
    if ((uint16_t)((sizeof k_format_line - 1u) + (sizeof k_firmware_key - 1u) + 1u +
                   (sizeof "# baseline_counts=0\n" - 1u) + (sizeof "# cpi=0\n" - 1u) + (sizeof "# sample_hz=0\n" - 1u) +
                   (sizeof k_header_row - 1u)) > ring_free(log)) {
        return FW_LOG_E_FULL;
    }
    while (version[version_len] != '\0' && version_len < 24u) ++version_len;
    /* Size of the whole block, to write all or nothing. */
    need = (uint16_t)(sizeof k_format_line - 1u);
    need = (uint16_t)(need + (sizeof k_firmware_key - 1u) + version_len + 1u);
    need = (uint16_t)(need + meta_line(line, "baseline_counts", meta->baseline_counts));
    need = (uint16_t)(need + meta_line(line, "cpi", meta->cpi));
    need = (uint16_t)(need + meta_line(line, "sample_hz", meta->sample_hz));
    need = (uint16_t)(need + (sizeof k_header_row - 1u));
    if (need > ring_free(log)) return FW_LOG_E_FULL;

    ring_put(log, k_format_line, (uint16_t)(sizeof k_format_line - 1u));
    ring_put(log, k_firmware_key, (uint16_t)(sizeof k_firmware_key - 1u));
    ring_put(log, version, version_len);
    ring_put(log, "\n", 1u);
    n = meta_line(line, "baseline_counts", meta->baseline_counts);
    ring_put(log, line, n);
    n = meta_line(line, "cpi", meta->cpi);
    ring_put(log, line, n);
    n = meta_line(line, "sample_hz", meta->sample_hz);
    ring_put(log, line, n);
    ring_put(log, k_header_row, (uint16_t)(sizeof k_header_row - 1u));
    return FW_LOG_OK;
}

void fw_log_drop_sample(fw_log_t *log) {
    if (log->lines_dropped != 0xFFFFu) ++log->lines_dropped;
}

fw_log_status_t fw_log_sample(fw_log_t *log, const fw_log_sample_t *s) {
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
    line[n++] = '\n';
    if ((uint16_t)n > ring_free(log)) {
        fw_log_drop_sample(log);
        return FW_LOG_DROPPED;
    }
    ring_put(log, line, n);
    ++log->lines_queued;
    return FW_LOG_OK;
}

uint8_t fw_log_drain(fw_log_t *log) {
    uint8_t sent = 0u;
    while (sent < FW_LOG_DRAIN_MAX_BYTES && log->tail != log->head && hal_uart_tx_ready()) {
        hal_uart_write(log->ring[log->tail & RING_MASK]);
        log->tail = (uint16_t)(log->tail + 1u);
        ++sent;
    }
    return sent;
}
