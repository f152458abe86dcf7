// SPDX-License-Identifier: MIT
// The serial commands (docs/serial-protocol.md) against the whole firmware in the simulated world: bytes into the
// board's RX pin at the line's rate, replies and metadata blocks read from its log, sampling checked all along.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "firmware_world.hpp"
#include "fw_cmd_text.hpp"
#include "hal_host.hpp"

extern "C" {
#include "fw_log.h"
}

namespace {

using drtest::kDefaultFields;
using drtest::lines_with;
using drtest::replies;
using drtest::with_crc;

std::vector<std::string> lines_of(const std::string& log) {
    std::vector<std::string> out;
    std::istringstream in(log);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

// Every sample line's seq follows the one before (a new segment may start anywhere: seq runs on).
void expect_no_sample_lost(const std::string& log) {
    long last = -1;
    int rows = 0;
    for (const auto& l : lines_of(log)) {
        if (l.empty() || l[0] == '#' || l.rfind("seq,", 0) == 0) continue;
        const long seq = std::stol(l.substr(0, l.find(',')));
        if (last >= 0) {
            EXPECT_EQ(seq, last + 1) << l;
        }
        last = seq;
        ++rows;
    }
    EXPECT_GT(rows, 50);
}

const std::string kSetFields = "102784,101952,35791394,102400,102656,4259842731,400,0,1650";

struct Board {
    fwsim::FirmwareWorld w{fwsim::WorldConfig{}};
    std::uint64_t t_us = 300000;
    Board() { w.run_until_us(t_us); }
    // Sends a line and runs the world 60 ms (the line and its reply take under 25 ms at 115200 baud).
    void send(const std::string& line) {
        w.send_to_board(line + "\n");
        t_us += 60000;
        w.run_until_us(t_us);
    }
};

}  // namespace

TEST(SerialCommands, VersionAndDefaultCalibration) {
    Board b;
    b.send(with_crc("!version"));
    b.send(with_crc("!get"));
    const auto r = replies(b.w.serial_log());
    ASSERT_EQ(r.size(), 2u) << b.w.serial_log();
    EXPECT_EQ(r[0], "#>ok,version,0.3.0");
    const std::string crc = drtest::crc8_hex(kDefaultFields);
    EXPECT_EQ(r[1], "#>ok,cal,default," + kDefaultFields + "," + crc);
    // The boot block names it.
    const auto named = lines_with(b.w.serial_log(), "# calibration=");
    ASSERT_EQ(named.size(), 1u);
    EXPECT_EQ(named[0], std::string("# calibration=default crc8=") + crc);
    EXPECT_EQ(lines_with(b.w.serial_log(), "# cpi=").at(0), "# cpi=203");
    EXPECT_EQ(lines_with(b.w.serial_log(), "# baseline_counts=").at(0), "# baseline_counts=813");
}

TEST(SerialCommands, SetIsReadBackNamedInANewBlockAndClearedWhileSamplingGoesOn) {
    Board b;
    b.send(with_crc("!set," + kSetFields));
    b.send(with_crc("!get"));
    b.send(with_crc("!clear"));
    b.send(with_crc("!get"));
    const std::string log = b.w.serial_log();
    const auto r = replies(log);
    ASSERT_EQ(r.size(), 4u) << log;
    const std::string crc = drtest::crc8_hex(kSetFields);
    EXPECT_EQ(r[0], std::string("#>ok,set,") + crc);
    EXPECT_EQ(r[1], "#>ok,cal,uploaded," + kSetFields + "," + crc);
    EXPECT_EQ(r[2].substr(0, 11), "#>ok,clear,");
    EXPECT_EQ(r[3].substr(0, 17 + kDefaultFields.size()), "#>ok,cal,default," + kDefaultFields);
    // Three blocks: boot, after set (the new calibration's unit and D), after clear.
    const auto named = lines_with(log, "# calibration=");
    ASSERT_EQ(named.size(), 3u) << log;
    EXPECT_EQ(named[1], std::string("# calibration=stored crc8=") + crc);
    EXPECT_EQ(named[2].rfind("# calibration=default", 0), 0u);
    const auto cpis = lines_with(log, "# cpi=");
    ASSERT_EQ(cpis.size(), 3u);
    EXPECT_EQ(cpis[1], "# cpi=400");
    EXPECT_EQ(cpis[2], "# cpi=203");
    EXPECT_EQ(lines_with(log, "# baseline_counts=").at(1), "# baseline_counts=1650");
    // Tracking never paused: every period sampled, every line sent.
    const auto s = b.w.stats();
    EXPECT_EQ(s.late_samples, 0u);
    EXPECT_EQ(s.log_lines_dropped, 0u);
    EXPECT_LE(s.max_sample_gap_us, fwsim::firmware_sample_period_us() + 100u);
    expect_no_sample_lost(log);
}

TEST(SerialCommands, RefusedLinesChangeNothing) {
    Board b;
    const std::string good = with_crc("!set," + kSetFields);
    std::string flipped = good;
    flipped[8] = static_cast<char>(flipped[8] ^ 0x01);
    std::string range = "!set," + kSetFields;
    range.replace(range.rfind(',') + 1, std::string::npos, "15");  // D below the core's minimum
    const std::vector<std::pair<std::string, std::string>> cases = {
        {flipped, "crc"},
        {good.substr(0, good.size() - 5), "crc"},  // cut short: the last field taken as the crc8
        {good.substr(0, 20), "syntax"},            // cut inside a number: its last field is no crc8
        {with_crc(range), "range"},
        {with_crc("!set,1,2"), "fields"},
        {with_crc("!reboot"), "verb"},
        {"hello", "syntax"},
        {std::string(200, 'x'), "long"},
    };
    for (const auto& c : cases) b.send(c.first);
    b.send(with_crc("!get"));
    const std::string log = b.w.serial_log();
    const auto r = replies(log);
    ASSERT_EQ(r.size(), cases.size() + 1) << log;
    for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(r[i], "#>err," + cases[i].second) << cases[i].first;
    EXPECT_EQ(r.back().substr(0, 17), "#>ok,cal,default,");
    EXPECT_EQ(lines_with(log, "# format=").size(), 1u) << "no new segment";
    EXPECT_EQ(b.w.stats().late_samples, 0u);
    expect_no_sample_lost(log);
}

TEST(SerialCommands, ReceiveErrorsRefuseTheirLine) {
    Board b;
    const std::string good = with_crc("!version");
    // A framing error in the middle of a line (a byte sent at the wrong rate).
    b.w.send_to_board(good.substr(0, 4));
    b.t_us += 5000;
    b.w.run_until_us(b.t_us);
    hal_host::uart_rx_framing_error();
    b.send(good.substr(4));
    // An overrun (the vector held off past the receiver's FIFO).
    b.w.send_to_board(good.substr(0, 3));
    b.t_us += 5000;
    b.w.run_until_us(b.t_us);
    hal_host::uart_rx_overrun();
    b.send(good.substr(3));
    b.send(good);
    const auto r = replies(b.w.serial_log());
    ASSERT_EQ(r.size(), 3u) << b.w.serial_log();
    EXPECT_EQ(r[0], "#>err,rx");
    EXPECT_EQ(r[1], "#>err,rx");
    EXPECT_EQ(r[2], "#>ok,version,0.3.0");
}

TEST(SerialCommands, AFloodOfGarbageNeverStopsSampling) {
    Board b;
    std::string junk;
    std::uint32_t x = 12345;
    for (int i = 0; i < 3000; ++i) {
        x = x * 1103515245u + 12345u;
        junk.push_back(static_cast<char>((x >> 16) & 0xFF));
    }
    b.w.send_to_board(junk);  // 260 ms of bytes at the line's rate
    b.t_us += 400000;
    b.w.run_until_us(b.t_us);
    b.send("\n" + with_crc("!get"));
    const std::string log = b.w.serial_log();
    const auto r = replies(log);
    ASSERT_FALSE(r.empty());
    EXPECT_EQ(r.back().substr(0, 17), "#>ok,cal,default,");
    EXPECT_EQ(lines_with(log, "# format=").size(), 1u);
    EXPECT_EQ(b.w.stats().late_samples, 0u);
    expect_no_sample_lost(log);
}
