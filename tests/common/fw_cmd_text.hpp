// SPDX-License-Identifier: MIT
// Serial command lines for the tests (docs/serial-protocol.md): the text with its crc8, as drtool would send it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "fw_log.h"
}

namespace drtest {

// Two lowercase hex digits of the log's CRC-8 (fw_log_crc8) of text.
inline std::string crc8_hex(const std::string& text) {
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02x", fw_log_crc8(0, text.data(), static_cast<std::uint8_t>(text.size())));
    return hex;
}

// body + "," + its crc8: a command line without its '\n'.
inline std::string with_crc(const std::string& body) { return body + "," + crc8_hex(body); }

// The nine set fields of the firmware's compiled-in calibration (a get reply's, at the nominal 203 cpi, D = 813).
inline const std::string kDefaultFields = "51968,51968,0,51968,51968,0,203,0,813";

// The lines of a log that start with prefix, in order.
inline std::vector<std::string> lines_with(const std::string& log, const std::string& prefix) {
    std::vector<std::string> out;
    std::istringstream in(log);
    for (std::string l; std::getline(in, l);)
        if (l.rfind(prefix, 0) == 0) out.push_back(l);
    return out;
}

// The board's replies ("#>" lines) in a log, each without its line's crc8.
inline std::vector<std::string> replies(const std::string& log) {
    std::vector<std::string> out;
    for (const auto& l : lines_with(log, "#>")) out.push_back(l.substr(0, l.rfind(',')));
    return out;
}

}  // namespace drtest
