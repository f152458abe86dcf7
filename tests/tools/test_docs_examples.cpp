// SPDX-License-Identifier: MIT
// The examples the docs show are real: docs/trace-format.md's board log is the start of the firmware's own log
// (drtool fw-sim --log) and replays bit for bit with --check-board, as the page says.
#include "tool_test_util.hpp"

namespace tooltest {
namespace {

// The lines of the first fenced code block after `marker` in a docs page.
std::vector<std::string> code_block_after(const std::string& page, const std::string& marker) {
    std::ifstream in(std::string(DR_SOURCE_DIR) + "/docs/" + page);
    std::vector<std::string> lines;
    bool seen = false, inside = false;
    for (std::string l; std::getline(in, l);) {
        if (!seen) {
            seen = l.find(marker) != std::string::npos;
            continue;
        }
        if (l.rfind("```", 0) == 0) {
            if (inside) break;
            inside = true;
            continue;
        }
        if (inside) lines.push_back(l);
    }
    return lines;
}

class DocsExamples : public TempDirTest {};

TEST_F(DocsExamples, TheTraceFormatPagesBoardLogIsTheFirmwaresAndReplaysBitForBit) {
    const std::vector<std::string> ex = code_block_after("trace-format.md", "The start of a log from the firmware");
    ASSERT_GT(ex.size(), 10u);
    std::string text;
    std::size_t data_rows = 0;
    for (const auto& l : ex) {
        text += l + "\n";
        if (!l.empty() && l[0] != '#' && l.rfind("seq,", 0) != 0) ++data_rows;
    }
    // Every line but the comment that stands for the rows left out is a line of the firmware's log, in order.
    const std::string log = path("serial.csv");
    const Result sim = run("fw-sim --log " + log);
    ASSERT_EQ(sim.code, 0) << sim.err;
    std::ifstream in(log);
    std::vector<std::string> log_lines;
    for (std::string l; std::getline(in, l);) log_lines.push_back(l);
    std::size_t at = 0;
    for (const auto& l : ex) {
        if (l.rfind("# ...", 0) == 0) continue;
        while (at < log_lines.size() && log_lines[at] != l) ++at;
        ASSERT_LT(at, log_lines.size()) << "not in the firmware's log (in this order): " << l;
        ++at;
    }
    // And the excerpt itself replays through the board's pipeline to the board's pose on every row.
    const Result r = run("replay --check-board " + write("example.csv", text));
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("board pose " + std::to_string(data_rows) + "/" + std::to_string(data_rows) + " bit-identical"),
              std::string::npos)
        << r.out;
}

}  // namespace
}  // namespace tooltest
