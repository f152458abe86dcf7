// SPDX-License-Identifier: MIT
// drtool's subcommand registry. Each subcommand lives in its own cmd_*.cpp, compiled into the
// drtool executable, and registers itself with a static DRTOOL_SUBCOMMAND(...) object:
//
//   static void setup(CLI::App& sub, drtool::Runner& run) {
//       auto opts = std::make_shared<Options>();
//       sub.add_option("trace", opts->path, "...")->required();
//       run = [opts] { return do_it(*opts); };   // returns an ExitCode; throws InputError on bad input
//   }
//   DRTOOL_SUBCOMMAND(replay, "replay", "Replay a trace through the fixed-point core", setup);
//
// main() parses, then calls the chosen subcommand's runner. InputError -> message on stderr, exit 1;
// parse errors and UsageError -> exit 2.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "errors.hpp"

namespace drtool {

using Runner = std::function<ExitCode()>;
using Setup = void (*)(CLI::App& sub, Runner& run);

struct Subcommand {
    const char* name;
    const char* description;
    Setup setup;
};

std::vector<Subcommand>& subcommand_registry();

// Option checks with plain messages. CLI11's PositiveNumber, NonNegativeNumber and Range<double> let "nan"
// through, print DBL_MAX as a 309-digit bound, and call a non-number "not in range".
namespace checks {

// A finite number in [lo, hi] (lo_open: lo itself excluded); what = how the message names the range.
inline CLI::Validator number(double lo, double hi, bool lo_open, std::string what) {
    return CLI::Validator(
        [lo, hi, lo_open, what](std::string& text) -> std::string {
            const char* b = text.c_str();
            char* e = nullptr;
            const double v = std::strtod(b, &e);
            if (text.empty() || e != b + text.size() || !std::isfinite(v) || v > hi || v < lo || (lo_open && v == lo))
                return "must be " + what + ", not '" + text + "'";
            return std::string();
        },
        "NUMBER");
}
inline CLI::Validator positive() { return number(0.0, HUGE_VAL, true, "a positive number"); }
inline CLI::Validator positive_upto(double hi) {
    char what[64];
    std::snprintf(what, sizeof what, "a positive number up to %g", hi);
    return number(0.0, hi, true, what);
}
inline CLI::Validator non_negative() { return number(0.0, HUGE_VAL, false, "a number >= 0"); }
inline CLI::Validator range(double lo, double hi) {
    char what[64];
    std::snprintf(what, sizeof what, "a number in %g..%g", lo, hi);
    return number(lo, hi, false, what);
}
// An integer in [lo, hi] (decimal digits, an optional sign).
inline CLI::Validator integer(long long lo, long long hi, std::string what = std::string()) {
    if (what.empty()) what = "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
    return CLI::Validator(
        [lo, hi, what](std::string& text) -> std::string {
            long long v = 0;
            const char* b = text.c_str() + ((!text.empty() && text[0] == '+') ? 1 : 0);
            const auto [p, ec] = std::from_chars(b, text.c_str() + text.size(), v);
            if (b == text.c_str() + text.size() || ec != std::errc() || p != text.c_str() + text.size() || v < lo || v > hi)
                return "must be " + what + ", not '" + text + "'";
            return std::string();
        },
        "INT");
}
// D, the distance between the mice in counts: the core's range.
inline CLI::Validator baseline_counts() {
    return integer(16, 65535, "an integer in 16..65535 (the core's range of D, counts)");
}

}  // namespace checks

struct SubcommandRegistrar {
    explicit SubcommandRegistrar(const Subcommand& s) { subcommand_registry().push_back(s); }
};

// Shown by long-running subcommands on stderr when it is a terminal: "name: n/total".
class Progress {
  public:
    explicit Progress(std::string label);
    void update(unsigned long long done);  // cheap: prints at most every 2^16 calls
    void finish();
    // Before another message on stderr: ends a progress line that is showing (the next update starts a new one).
    void break_line();

  private:
    std::string label_;
    bool enabled_;
    unsigned long long last_ = 0;
};

}  // namespace drtool

#define DRTOOL_SUBCOMMAND(id, name, description, setup) \
    static const ::drtool::SubcommandRegistrar drtool_registrar_##id({name, description, setup})
