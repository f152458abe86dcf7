// SPDX-License-Identifier: MIT
#include "errors.hpp"

#include <cstdio>

namespace drtool {

std::string shown(std::string_view text, std::size_t max_bytes) {
    const bool cut = text.size() > max_bytes;
    if (cut) text = text.substr(0, max_bytes);
    std::string out;
    out.reserve(text.size() + 8);
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 || c == 0x7F) {  // NUL, tabs, escapes...: visible, and a NUL does not end the message
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\x%02X", static_cast<unsigned>(c));
            out += esc;
        } else {
            out += ch;
        }
    }
    if (cut) out += "...";
    return out;
}

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string where(const std::string& file, unsigned long line, const std::string& reason, const std::string& text) {
    std::string msg = file + ":" + std::to_string(line) + ": " + reason;
    if (!text.empty()) msg += ": '" + shown(text) + "'";
    return msg;
}

}  // namespace drtool
