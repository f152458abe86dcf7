// SPDX-License-Identifier: MIT
// drtool: the host tools of the two-mouse dead-reckoning project, as subcommands.
#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "dead_reckoning.h"
#include "subcommand.hpp"

namespace drtool {

std::vector<Subcommand>& subcommand_registry() {
    static std::vector<Subcommand> registry;
    return registry;
}

Progress::Progress(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}

void Progress::update(unsigned long long done) {
    if (!enabled_ || (done & 0xFFFFu) != 0u || done == last_) return;
    last_ = done;
    std::cerr << '\r' << label_ << ": " << done << " rows" << std::flush;
}

void Progress::finish() {
    if (enabled_ && last_ != 0) std::cerr << '\r' << label_ << ": " << last_ << " rows, done\n";
}

void Progress::break_line() {
    if (enabled_ && last_ != 0) std::cerr << '\n';
}

}  // namespace drtool

int main(int argc, char** argv) {
    CLI::App app{"drtool: replay, simulate, evaluate and plot two-mouse dead reckoning (core " DR_VERSION_STRING ")"};
    app.require_subcommand(1);
    app.set_version_flag("--version", DR_VERSION_STRING);
    auto& reg = drtool::subcommand_registry();
    std::sort(reg.begin(), reg.end(), [](const auto& a, const auto& b) { return std::string(a.name) < b.name; });
    std::vector<std::pair<CLI::App*, drtool::Runner>> subs;
    subs.reserve(reg.size());
    for (const auto& s : reg) {
        CLI::App* sub = app.add_subcommand(s.name, s.description);
        subs.emplace_back(sub, drtool::Runner{});
        s.setup(*sub, subs.back().second);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // "A subcommand is required" would hide the cause when the first word is a misspelt subcommand or option.
        const std::vector<std::string> rest = app.remaining();
        if (app.get_subcommands().empty() && !rest.empty() && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
            std::cerr << "drtool: '" << rest.front() << "' is not a subcommand or option of drtool (drtool --help lists them)\n";
            return static_cast<int>(drtool::ExitCode::kUsage);
        }
        int rc = app.exit(e);
        return rc == 0 ? 0 : static_cast<int>(drtool::ExitCode::kUsage);
    }
    try {
        for (auto& [sub, run] : subs) {
            if (sub->parsed() && run) return static_cast<int>(run());
        }
    } catch (const drtool::InputError& e) {
        std::cerr << "drtool: error: " << e.what() << '\n';
        return static_cast<int>(drtool::ExitCode::kBadInput);
    } catch (const drtool::UsageError& e) {
        std::cerr << "drtool: usage error: " << e.what() << '\n';
        return static_cast<int>(drtool::ExitCode::kUsage);
    } catch (const std::exception& e) {
        std::cerr << "drtool: error: " << e.what() << '\n';
        return static_cast<int>(drtool::ExitCode::kBadInput);
    }
    return static_cast<int>(drtool::ExitCode::kUsage);
}
