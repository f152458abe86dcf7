// SPDX-License-Identifier: MIT
// The serial command parser (firmware/log/fw_cmd.h): every verb, every way a line can be refused, and the replies.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>

#include "fw_cmd_text.hpp"

extern "C" {
#include "dead_reckoning.h"
#include "fw_cmd.h"
#include "fw_log.h"
}

namespace {

using drtest::with_crc;

// Pushes text and a '\n'; returns whether the line came out ready, and leaves it in lb.
bool push_line(fw_cmd_line_t& lb, const std::string& text) {
    fw_cmd_line_clear(&lb);
    for (char c : text) EXPECT_EQ(fw_cmd_line_push(&lb, static_cast<std::uint8_t>(c)), FW_CMD_LINE_MORE);
    return fw_cmd_line_push(&lb, '\n') == FW_CMD_LINE_READY;
}

fw_cmd_status_t parse(const std::string& text, fw_cmd_t* out = nullptr) {
    fw_cmd_line_t lb;
    fw_cmd_t scratch{};
    const bool ready = push_line(lb, text);
    EXPECT_TRUE(ready) << "not a whole line: " << text;
    return fw_cmd_line_parse(&lb, out ? out : &scratch);
}

// A calibration drtool could fit: 401.5 and 398.25 cpi, a few degrees of yaw, 400 cpi unit, D = 1650.
const std::string kSetFields = "102784,101952,35791394,102400,102656,4259842731,400,0,1650";

std::string reply_text(const char* buf, std::uint8_t n) { return std::string(buf, n); }

// A reply's own crc8 holds.
void expect_reply_crc(const std::string& r) {
    ASSERT_GE(r.size(), 4u);
    ASSERT_EQ(r.back(), '\n');
    const std::size_t comma = r.rfind(',');
    ASSERT_NE(comma, std::string::npos);
    EXPECT_EQ(r.substr(comma + 1, 2), drtest::crc8_hex(r.substr(0, comma))) << r;
    EXPECT_EQ(r.find('='), std::string::npos) << "a reply is a comment, never metadata: " << r;
}

}  // namespace

TEST(FwCmd, EachVerbParses) {
    fw_cmd_t c{};
    EXPECT_EQ(parse(with_crc("!version"), &c), FW_CMD_OK);
    EXPECT_EQ(c.verb, FW_CMD_VERSION);
    EXPECT_EQ(parse(with_crc("!get"), &c), FW_CMD_OK);
    EXPECT_EQ(c.verb, FW_CMD_GET);
    EXPECT_EQ(parse(with_crc("!clear"), &c), FW_CMD_OK);
    EXPECT_EQ(c.verb, FW_CMD_CLEAR);
    ASSERT_EQ(parse(with_crc("!set," + kSetFields), &c), FW_CMD_OK);
    EXPECT_EQ(c.verb, FW_CMD_SET);
    EXPECT_EQ(c.params.mouse[0].cpi_x_q8, 102784u);
    EXPECT_EQ(c.params.mouse[0].cpi_y_q8, 101952u);
    EXPECT_EQ(c.params.mouse[0].yaw_bam32, 35791394u);
    EXPECT_EQ(c.params.mouse[1].cpi_x_q8, 102400u);
    EXPECT_EQ(c.params.mouse[1].cpi_y_q8, 102656u);
    EXPECT_EQ(c.params.mouse[1].yaw_bam32, 4259842731u);
    EXPECT_EQ(c.params.unit_cpi, 400u);
    EXPECT_EQ(c.params.pair_yaw_bam32, 0u);
    EXPECT_EQ(c.baseline_counts, 1650u);
    // The matrix is the core's own (dr_cal_init of the same parameters).
    dr_cal_t ref;
    ASSERT_EQ(dr_cal_init(&ref, &c.params), DR_CAL_OK);
    for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_EQ(c.cal.m_q24[i][k], ref.m_q24[i][k]);
}

TEST(FwCmd, CarriageReturnAndUppercaseCrcTaken) {
    std::string line = with_crc("!get");
    for (char& ch : line)
        if (ch >= 'a' && ch <= 'f' && &ch > &line[line.size() - 3]) ch = static_cast<char>(ch - 'a' + 'A');
    EXPECT_EQ(parse(line + "\r"), FW_CMD_OK);
}

TEST(FwCmd, BlankLineIsNoCommand) {
    fw_cmd_line_t lb;
    fw_cmd_line_clear(&lb);
    EXPECT_EQ(fw_cmd_line_push(&lb, '\r'), FW_CMD_LINE_MORE);
    EXPECT_EQ(fw_cmd_line_push(&lb, '\n'), FW_CMD_LINE_MORE);
    // ... unless a byte of it was lost: then it is answered (refused).
    fw_cmd_line_mark_rx_error(&lb);
    EXPECT_EQ(fw_cmd_line_push(&lb, '\n'), FW_CMD_LINE_READY);
    fw_cmd_t c{};
    EXPECT_EQ(fw_cmd_line_parse(&lb, &c), FW_CMD_E_RX);
}

TEST(FwCmd, EverySingleCharacterChangeIsRefused) {
    const std::string good = with_crc("!set," + kSetFields);
    for (std::size_t i = 0; i < good.size(); ++i) {
        for (int ch = 1; ch < 256; ++ch) {
            if (ch == good[i] || ch == '\n' || ch == '\r') continue;
            // The crc8's hex digits are read in either case: 'D' for 'd' is the same line.
            if (i + 2 >= good.size() && std::tolower(ch) == good[i]) continue;
            std::string bad = good;
            bad[i] = static_cast<char>(ch);
            fw_cmd_t c{};
            c.verb = 0xEE;
            ASSERT_NE(parse(bad, &c), FW_CMD_OK) << "position " << i << " char " << ch;
            ASSERT_EQ(c.verb, 0xEE) << "a refused line wrote its result";
        }
    }
}

TEST(FwCmd, EveryTruncationIsRefused) {
    for (const std::string& good : {with_crc("!set," + kSetFields), with_crc("!version"), with_crc("!clear")}) {
        for (std::size_t n = 1; n < good.size(); ++n) EXPECT_NE(parse(good.substr(0, n)), FW_CMD_OK) << n;
    }
}

TEST(FwCmd, NamesWhyALineIsRefused) {
    EXPECT_EQ(parse("!get,00"), FW_CMD_E_CRC);
    EXPECT_EQ(parse("get,00"), FW_CMD_E_SYNTAX);
    EXPECT_EQ(parse("!get,0"), FW_CMD_E_SYNTAX);
    EXPECT_EQ(parse("!get,zz"), FW_CMD_E_SYNTAX);
    EXPECT_EQ(parse("!get"), FW_CMD_E_FIELDS);
    EXPECT_EQ(parse(with_crc("!reboot")), FW_CMD_E_VERB);
    EXPECT_EQ(parse(with_crc("!gett")), FW_CMD_E_VERB);
    EXPECT_EQ(parse(with_crc("!ge")), FW_CMD_E_VERB);
    EXPECT_EQ(parse(with_crc("!get,1")), FW_CMD_E_FIELDS);
    EXPECT_EQ(parse(with_crc("!set,1,2,3")), FW_CMD_E_FIELDS);
    EXPECT_EQ(parse(with_crc("!set," + kSetFields + ",7")), FW_CMD_E_FIELDS);
    EXPECT_EQ(parse(with_crc("!set,,,,,,,,,,,,,,,")), FW_CMD_E_FIELDS);
    EXPECT_EQ(parse(with_crc("!set,102784,,35791394,102400,102656,0,400,0,1650")), FW_CMD_E_SYNTAX);
    EXPECT_EQ(parse(with_crc("!set,+102784,101952,35791394,102400,102656,0,400,0,1650")), FW_CMD_E_SYNTAX);
    EXPECT_EQ(parse(with_crc("!set,102784, 101952,35791394,102400,102656,0,400,0,1650")), FW_CMD_E_SYNTAX);
    EXPECT_EQ(parse(std::string(FW_CMD_LINE_MAX + 1, 'x')), FW_CMD_E_LONG);
    EXPECT_EQ(parse(with_crc("!get") + std::string(FW_CMD_LINE_MAX, ' ')), FW_CMD_E_LONG);
}

TEST(FwCmd, OutOfRangeValuesAreRefused) {
    // (field index, value): every limit the core and the protocol set, just outside it.
    const struct {
        int field;
        const char* value;
    } cases[] = {
        {0, "4294967296"},               // over 2^32 - 1
        {0, "99999999999"}, {0, "255"},  // cpi below 1 (DR_CAL_CPI_Q8_MIN)
        {1, "2147483648"},               // over DR_CAL_CPI_Q8_MAX
        {4, "0"},           {6, "0"},    // unit_cpi 0
        {6, "65536"},                    // unit_cpi over 16 bits
        {6, "60000"},                    // unit_cpi / cpi >= 127: the Q24 coefficients overflow
        {8, "15"},                       // D below DR_BASELINE_MIN_COUNTS
        {8, "65536"},
    };
    for (const auto& k : cases) {
        std::string fields[9];
        std::size_t at = 0;
        for (int i = 0; i < 9; ++i) {
            const std::size_t comma = kSetFields.find(',', at);
            fields[i] = kSetFields.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
            at = comma + 1;
        }
        fields[k.field] = k.value;
        std::string body = "!set";
        for (const auto& f : fields) body += "," + f;
        EXPECT_EQ(parse(with_crc(body)), FW_CMD_E_RANGE) << body;
    }
    // The limits themselves are taken.
    EXPECT_EQ(parse(with_crc("!set,256,256,0,256,256,0,100,4294967295,16")), FW_CMD_OK);
}

TEST(FwCmd, ReceiveErrorsAndLongLinesOutrankTheText) {
    fw_cmd_line_t lb;
    fw_cmd_t c{};
    ASSERT_TRUE(push_line(lb, with_crc("!get")));
    EXPECT_EQ(fw_cmd_line_parse(&lb, &c), FW_CMD_OK);
    fw_cmd_line_mark_rx_error(&lb);
    EXPECT_EQ(fw_cmd_line_parse(&lb, &c), FW_CMD_E_RX);
    fw_cmd_line_clear(&lb);
    EXPECT_EQ(lb.len, 0u);
    EXPECT_EQ(lb.flags, 0u);
}

TEST(FwCmd, RepliesCarryTheirCrcAndNoMetadata) {
    char buf[FW_CMD_REPLY_MAX];
    for (int st = FW_CMD_E_CRC; st <= FW_CMD_E_EEPROM; ++st) {
        const std::string r = reply_text(buf, fw_cmd_reply_error(buf, static_cast<fw_cmd_status_t>(st)));
        expect_reply_crc(r);
        EXPECT_EQ(r.rfind("#>err,", 0), 0u) << r;
        EXPECT_NE(r.find(fw_cmd_reason(static_cast<fw_cmd_status_t>(st))), std::string::npos);
    }
    EXPECT_STREQ(fw_cmd_reason(FW_CMD_E_RANGE), "range");
    EXPECT_STREQ(fw_cmd_reason(FW_CMD_OK), "ok");
    std::string r = reply_text(buf, fw_cmd_reply_version(buf, "0.3.0"));
    expect_reply_crc(r);
    EXPECT_EQ(r.substr(0, r.rfind(',')), "#>ok,version,0.3.0");
    r = reply_text(buf, fw_cmd_reply_changed(buf, FW_CMD_SET, 0x5c));
    EXPECT_EQ(r.substr(0, r.rfind(',')), "#>ok,set,5c");
    expect_reply_crc(r);
    r = reply_text(buf, fw_cmd_reply_changed(buf, FW_CMD_CLEAR, 0x0a));
    EXPECT_EQ(r.substr(0, r.rfind(',')), "#>ok,clear,0a");
}

TEST(FwCmd, GetReplyRoundTripsThroughSet) {
    fw_cmd_t c{};
    ASSERT_EQ(parse(with_crc("!set," + kSetFields), &c), FW_CMD_OK);
    char buf[FW_CMD_REPLY_MAX];
    const std::uint8_t n = fw_cmd_reply_cal(buf, 1, &c.params, c.baseline_counts);
    ASSERT_LE(n, FW_CMD_REPLY_MAX);
    const std::string r = reply_text(buf, n);
    expect_reply_crc(r);
    const std::string head = "#>ok,cal,uploaded,";
    ASSERT_EQ(r.rfind(head, 0), 0u) << r;
    const std::string body = r.substr(0, r.rfind(','));  // ... without the line's crc8
    const std::string fields = body.substr(head.size(), body.rfind(',') - head.size());
    EXPECT_EQ(fields, kSetFields);
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02x", fw_cmd_cal_crc8(&c.params, c.baseline_counts));
    EXPECT_EQ(body.substr(body.rfind(',') + 1), hex);
    EXPECT_EQ(fw_cmd_cal_crc8(&c.params, c.baseline_counts),
              fw_log_crc8(0, kSetFields.data(), static_cast<std::uint8_t>(kSetFields.size())));
    // The longest reply fits its buffer.
    dr_cal_params_t big{};
    for (auto& m : big.mouse) m = {4294967295u, 4294967295u, 4294967295u};
    big.unit_cpi = 65535;
    big.pair_yaw_bam32 = 4294967295u;
    const std::uint8_t nbig = fw_cmd_reply_cal(buf, 1, &big, 65535);
    EXPECT_LE(nbig, FW_CMD_REPLY_MAX);
    EXPECT_EQ(std::string(buf, 18), "#>ok,cal,uploaded,");
    EXPECT_EQ(std::string(buf, fw_cmd_reply_cal(buf, 0, &big, 65535)).rfind("#>ok,cal,default,", 0), 0u);
}

TEST(FwCmd, NominalCalibrationIsTheIdentity) {
    // What the firmware reports as its default without a header: every axis at the nominal cpi, no yaw. Through
    // dr_cal_init it is exactly the identity the firmware applies (dr_cal_init_identity).
    const std::string nominal = "51968,51968,0,51968,51968,0,203,0,813";  // 203 cpi * 256
    fw_cmd_t c{};
    ASSERT_EQ(parse(with_crc("!set," + nominal), &c), FW_CMD_OK);
    dr_cal_t id;
    dr_cal_init_identity(&id);
    for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_EQ(c.cal.m_q24[i][k], id.m_q24[i][k]) << i << "," << k;
}
