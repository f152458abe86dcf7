// SPDX-License-Identifier: MIT
// drtool replay's parallel path (docs/replay-fast.md) against the sequential one (DRTOOL_REPLAY_SEQUENTIAL=1): the
// same stdout, stderr and exit code on every trace, the parallel path taken on the traces of its subset
// (DRTOOL_REPLAY_SHOW_PATH=1 says which ran), and the sequential replay from the start on anything else.
#include <cstdint>
#include <functional>
#include <random>
#include <sstream>

#include "tool_test_util.hpp"

namespace tooltest {
namespace {

struct Reading {
    int xl, yl, xr, yr;
};
using Gen = std::function<Reading(std::mt19937_64&)>;

int uni(std::mt19937_64& r, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(r); }

// A curvy drive: both mice forward, a slowly changing turn, a little noise in x.
Reading curvy(std::mt19937_64& r) {
    const int f = uni(r, 0, 60), t = uni(r, -6, 6), x = uni(r, -2, 2);
    return {x + uni(r, -1, 1), f - t, x + uni(r, -1, 1), f + t};
}

std::string trace_text(std::size_t rows, std::uint64_t seed, const Gen& g, unsigned d = 1600, bool seq = true,
                       std::uint64_t seq0 = 0) {
    std::mt19937_64 rng(seed);
    std::ostringstream s;
    s << "# format=dr_trace_v1\n# baseline_counts=" << d << "\n# cpi=400\n";
    s << (seq ? "seq,left_dx,left_dy,right_dx,right_dy\n" : "right_dy,left_dx,right_dx,left_dy\n");
    for (std::size_t i = 0; i < rows; ++i) {
        const Reading v = g(rng);
        if (seq)
            s << (seq0 + i) << ',' << v.xl << ',' << v.yl << ',' << v.xr << ',' << v.yr << '\n';
        else
            s << v.yr << ',' << v.xl << ',' << v.xr << ',' << v.yl << '\n';
    }
    return s.str();
}

class ReplayFast : public TempDirTest {
  protected:
    // Replays the file both ways (small blocks for the parallel one, so that many block boundaries are crossed
    // unless block_bytes is given) and checks they agree; returns the path the parallel run took ("parallel" or
    // "sequential (...)").
    // env: more variables for the parallel runs.
    std::string compare(const std::string& file, const std::string& args = "", const std::string& block_bytes = "4096",
                        const std::string& env = "") {
        const std::string tail = " replay " + file + (args.empty() ? "" : " " + args);
        const Result seq = run_shell("DRTOOL_REPLAY_SEQUENTIAL=1 " + std::string(DRTOOL_PATH) + tail, dir_);
        std::string taken[2];
        for (int simd = 0; simd < 2; ++simd) {  // the AVX2 parse and step where the CPU has them, and the scalar ones
            const Result par = run_shell(env + (simd ? "" : "DRTOOL_REPLAY_NO_SIMD=1 ") + "DRTOOL_REPLAY_SHOW_PATH=1 DRTOOL_REPLAY_BLOCK_BYTES=" +
                                             block_bytes + " " + std::string(DRTOOL_PATH) + tail,
                                         dir_);
            const std::string first = "drtool: replay: ";
            EXPECT_EQ(par.err.rfind(first, 0), 0u) << par.err;
            const std::size_t nl = par.err.find('\n');
            taken[simd] = par.err.substr(first.size(), nl - first.size());
            EXPECT_EQ(par.out, seq.out) << taken[simd] << " simd " << simd;
            EXPECT_EQ(par.err.substr(nl + 1), seq.err) << taken[simd] << " simd " << simd;
            EXPECT_EQ(par.code, seq.code) << taken[simd] << " simd " << simd;
        }
        // both take the same path (the reason for a fallback may differ: each parse stops at its own first check)
        EXPECT_EQ(taken[0] == "parallel", taken[1] == "parallel") << taken[0] << " / " << taken[1];
        return taken[1];
    }
    std::string compare_text(const std::string& name, const std::string& text, const std::string& args = "") {
        return compare(write(name, text), args);
    }
};

TEST_F(ReplayFast, CurvyTracesGiveTheSequentialSummary) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        SCOPED_TRACE(seed);
        const std::string f = write("c.csv", trace_text(60000 + seed * 777, seed, curvy, 1600, true, seed * 1000));
        EXPECT_EQ(compare(f), "parallel");
        EXPECT_EQ(compare(f, "", "1000000"), "parallel");  // one block
        EXPECT_EQ(compare(f, "", "4096", "DRTOOL_REPLAY_THREADS=1 "), "parallel");
        EXPECT_EQ(compare(f, "", "4096", "DRTOOL_REPLAY_THREADS=3 "), "parallel");  // more threads than CPUs
        EXPECT_EQ(compare(f, "--baseline-counts 40"), "parallel");  // turns beyond the fast path's pi/16
        EXPECT_EQ(compare(f, "-q"), "parallel");
    }
}

TEST_F(ReplayFast, ColumnsInAnotherOrderAndNoSeq) {
    EXPECT_EQ(compare_text("n.csv", trace_text(30000, 7, curvy, 1600, false)), "parallel");
}

TEST_F(ReplayFast, ReadingsOutsideTheFastPathAndRotationSaturation) {
    // readings up to +-3000 (the general path), and D = 16 (rotations of half a turn and more: saturated steps)
    const Gen wide = [](std::mt19937_64& r) -> Reading {
        return {uni(r, -3000, 3000), uni(r, -3000, 3000), uni(r, -3000, 3000), uni(r, -3000, 3000)};
    };
    const std::string f = write("w.csv", trace_text(40000, 8, wide, 16));
    EXPECT_EQ(compare(f), "parallel");
    const Result res = run("replay " + f);
    EXPECT_EQ(res.out.find("saturated steps 0;"), std::string::npos) << res.out;
    // readings at and around the fast path's bounds (-255..256, |S_x| + |S_y| <= 255)
    const Gen edge = [](std::mt19937_64& r) -> Reading {
        return {uni(r, -257, 258), uni(r, -257, 258), uni(r, -257, 258), uni(r, -257, 258)};
    };
    EXPECT_EQ(compare_text("e.csv", trace_text(40000, 9, edge, 1600)), "parallel");
    // int16 extremes
    const Gen ext = [](std::mt19937_64& r) -> Reading {
        const int v[] = {-32768, 32767, -1, 0, 1, 255, 256, -255, -256};
        return {v[uni(r, 0, 8)], v[uni(r, 0, 8)], v[uni(r, 0, 8)], v[uni(r, 0, 8)]};
    };
    EXPECT_EQ(compare_text("x.csv", trace_text(2000, 10, ext, 100)), "parallel");
}

// The AVX2 parse takes a row by a table of its count part (at most 16 bytes, each count at most 4 characters) and seq
// of at most 8 digits, and any other row the slow way: rows of both kinds, mixed, and a block whose first row is slow.
TEST_F(ReplayFast, RowsTheParseTableDoesNotHold) {
    // seq across 10^8 (8 digits, then 9), and far beyond it
    EXPECT_EQ(compare_text("s8.csv", trace_text(30000, 13, curvy, 1600, true, 99990000)), "parallel");
    EXPECT_EQ(compare_text("s17.csv", trace_text(3000, 14, curvy, 1600, true, 100000000000000000u)), "parallel");
    // count parts of 11, 12 and 13 characters (sum of the four lengths; the table holds up to 11), and counts of 5 and 6
    const Gen lengths = [](std::mt19937_64& r) -> Reading {
        const int v[] = {-99, 999, -999, 99, 9, -9, 0, 1000, -1000, 9999, -9999, 10000, -10000, -32768};
        return {v[uni(r, 0, 13)], v[uni(r, 0, 13)], v[uni(r, 0, 13)], v[uni(r, 0, 13)]};
    };
    EXPECT_EQ(compare_text("l.csv", trace_text(30000, 15, lengths, 1600)), "parallel");
    const std::string l9 = trace_text(30000, 16, lengths, 1600, true, 99999000);
    EXPECT_EQ(compare_text("l9.csv", l9), "parallel");
    // two rows swapped (inside a block, so that only the check of each row sees it) among the slow rows and among the
    // table's rows, and a gap in the last block (no block boundary after it)
    for (const double at : {0.75, 0.01, 0.9999}) {
        SCOPED_TRACE(at);
        const std::size_t a = l9.find('\n', static_cast<std::size_t>(static_cast<double>(l9.size()) * at)) + 1;
        const std::size_t b = l9.find('\n', a) + 1, c = l9.find('\n', b) + 1;
        const std::string swapped = l9.substr(0, a) + l9.substr(b, c - b) + l9.substr(a, b - a) + l9.substr(c);
        EXPECT_EQ(compare_text("swap.csv", swapped).rfind("sequential", 0), 0u);
        EXPECT_EQ(compare_text("gap.csv", l9.substr(0, a) + l9.substr(b)).rfind("sequential", 0), 0u);
    }
}

TEST_F(ReplayFast, APositionThatCouldSaturateFallsBack) {
    // 30000 counts forward per sample: after ~72,000 samples y passes 2^31 counts, and the core saturates it
    const Gen fwd = [](std::mt19937_64&) -> Reading { return {0, 30000, 0, 30000}; };
    const std::string taken = compare_text("s.csv", trace_text(80000, 11, fwd, 1600));
    EXPECT_EQ(taken.rfind("sequential", 0), 0u) << taken;
    const Result r = run("replay " + path("s.csv"));
    EXPECT_EQ(r.out.find("saturated steps 0;"), std::string::npos) << r.out;
    // 20000 samples of it: no saturation, but the bound is not far: parallel
    EXPECT_EQ(compare_text("t.csv", trace_text(20000, 11, fwd, 1600)), "parallel");
}

// Every irregularity falls back to the sequential replay from the start, with the same output, warnings and errors.
TEST_F(ReplayFast, AnythingOutsideTheSubsetFallsBack) {
    const std::string good = trace_text(20000, 12, curvy);
    const std::size_t mid = good.find('\n', good.size() / 2) + 1;  // the start of a line in the middle
    const std::string head = good.substr(0, mid), rest = good.substr(mid);
    const std::size_t next = rest.find('\n') + 1;
    const std::string line = rest.substr(0, next - 1);  // that line, without its '\n'
    const std::string after = rest.substr(next);
    auto with_field = [&](int k, const std::string& text) {  // the line with its field k replaced
        std::vector<std::string> f = split(line, ',');
        f[static_cast<std::size_t>(k)] = text;
        std::string s;
        for (std::size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
        return head + s + "\n" + after;
    };
    std::string crlf;
    for (char c : good) crlf += (c == '\n') ? std::string("\r\n") : std::string(1, c);
    std::string no_seq_gap = head + after;  // the line left out: a seq gap
    const std::size_t next2 = after.find('\n') + 1;  // that line and the next swapped: inside a block (4 KiB), so that
    const std::string swapped = head + after.substr(0, next2) + line + "\n" + after.substr(next2);  // only rows see it
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"comment", head + "# a comment\n" + rest},
        {"metadata", head + "# sample_hz=100\n" + rest},
        {"blank", head + "\n" + rest},
        {"crlf", crlf},
        {"cr_one_line", head + line + "\r\n" + after},
        {"cut_last_line", good.substr(0, good.size() - 4)},
        {"no_final_newline", good.substr(0, good.size() - 1)},
        {"seq_gap", no_seq_gap},
        {"seq_repeat", head + line + "\n" + rest},
        {"seq_swapped", swapped},
        {"repeated_header", head + "seq,left_dx,left_dy,right_dx,right_dy\n" + rest},
        {"leading_zero", with_field(1, "07")},
        {"minus_zero", with_field(2, "-0")},
        {"plus", with_field(3, "+5")},
        {"blank_in_field", with_field(4, " 5")},
        {"empty_field", with_field(1, "")},
        {"six_digits", with_field(2, "100000")},
        {"out_of_int16", with_field(3, "40000")},
        {"below_int16", with_field(3, "-32769")},
        {"not_a_number", with_field(4, "x")},
        {"seq_leading_zero", with_field(0, "0" + split(line, ',')[0])},
        {"seq_negative", with_field(0, "-1")},
        {"seq_of_19_digits", with_field(0, "1" + std::string(18, '0'))},
        {"seq_of_40_digits", with_field(0, std::string(40, '1'))},  // no separator in a row's first 32 bytes
        {"extra_field", head + line + ",1\n" + after},
        {"extra_long_field", head + line + ",123456789012\n" + after},  // its first four separators all commas
        {"missing_field", head + line.substr(0, line.rfind(',')) + "\n" + after},
        {"trailing_comma", head + line + ",\n" + after},
    };
    for (const auto& [name, text] : cases) {
        SCOPED_TRACE(name);
        const std::string taken = compare_text(name + ".csv", text);
        EXPECT_EQ(taken.rfind("sequential", 0), 0u) << taken;
    }
    // a column other than seq and the counts, a crc8 column, options, standard input
    const std::string extra = "# format=dr_trace_v1\n# baseline_counts=1600\nseq,left_dx,left_dy,right_dx,right_dy,t_us\n0,1,2,3,4,0\n1,1,2,3,4,10\n";
    EXPECT_EQ(compare_text("extra.csv", extra).rfind("sequential", 0), 0u);
    const std::string crc = "# format=dr_trace_v1\n# baseline_counts=1600\nseq,left_dx,left_dy,right_dx,right_dy,crc8\n0,1,2,3,4,00\n";
    EXPECT_EQ(compare_text("crc.csv", crc).rfind("sequential", 0), 0u);
    const std::string f = write("g.csv", good);
    EXPECT_EQ(compare(f, "-o -").rfind("sequential", 0), 0u);
    EXPECT_EQ(compare(f, "--reference").rfind("sequential", 0), 0u);
    EXPECT_EQ(compare(f, "--skip-bad-lines").rfind("sequential", 0), 0u);
    EXPECT_EQ(compare("- < " + f).rfind("sequential", 0), 0u);
    EXPECT_EQ(compare(f), "parallel");  // and the trace itself is in the subset
}

}  // namespace
}  // namespace tooltest
