// SPDX-License-Identifier: MIT
// Benchmark (prints figures; not a test): host replay throughput. Writes a deterministic trace of N rows
// (format v1, default 10,000,000 rows, ~180 MB) to a temporary file, then times on it, after one warm-up read (page
// cache), the best of R runs (default 7) of `wc -l FILE` and `drtool replay FILE`, interleaved, and the best of 3 of
// the sequential replay (DRTOOL_REPLAY_SEQUENTIAL=1) and of `drtool replay FILE -o /dev/null`; it prints replay_s,
// replay_sequential_s, replay_devnull_s, wc_l_s and their ratios (target: replay within 3x of wc -l), the path the
// replay took and whether its summary is the sequential replay's, byte for byte. Two floors
// under replay_s are timed too: dr_step alone over the same rows in memory, and a plain scalar parse of the file's
// integers (no checks, no core, no output) on one thread and on every core.
//
//   bench_replay DRTOOL [--rows N] [--repeat R] [--file PATH] [--keep]
#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "dead_reckoning.h"
#include "dr_avr_traces.hpp"

extern char** environ;

namespace {

// Runs argv with stdout to the file `out` and stderr to the file `err` (both /dev/null unless given), with `env` added
// to the environment (NAME=value entries); returns the wall time in seconds, or a negative value on failure.
double timed_run(const std::vector<std::string>& args, const std::vector<std::string>& env = {}, const std::string& out = "/dev/null",
                 const std::string& err = "/dev/null") {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1.0;
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return -1.0;
    const auto t1 = std::chrono::steady_clock::now();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1.0;
    return std::chrono::duration<double>(t1 - t0).count();
}

[[noreturn]] void command_failed(const std::vector<std::string>& args) {
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    std::fprintf(stderr, "bench_replay: command failed: %s\n", cmd.c_str());
    std::exit(1);
}

// A command and what it adds to the environment (NAME=value entries).
struct Cmd {
    std::vector<std::string> args;
    std::vector<std::string> env;
};

// The best times of the commands, their runs interleaved (run 1 of each, then run 2 of each, ...), so that a slower
// or faster spell of a shared machine falls on all of them alike.
std::vector<double> best_of(const std::vector<Cmd>& cmds, int repeat) {
    std::vector<double> best(cmds.size(), 1e300);
    for (int i = 0; i < repeat; ++i)
        for (std::size_t c = 0; c < cmds.size(); ++c) {
            const double t = timed_run(cmds[c].args, cmds[c].env);
            if (t < 0) command_failed(cmds[c].args);
            best[c] = std::min(best[c], t);
        }
    return best;
}

std::string file_text(const std::string& path) {
    std::string s;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
        std::fclose(f);
    }
    return s;
}

// What the command writes on stdout and on stderr (run once; tmp: a prefix for two files, removed).
std::pair<std::string, std::string> output_of(const Cmd& cmd, const std::string& tmp) {
    const std::string out = tmp + ".out", err = tmp + ".err";
    if (timed_run(cmd.args, cmd.env, out, err) < 0) command_failed(cmd.args);
    std::pair<std::string, std::string> r{file_text(out), file_text(err)};
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

// The core alone over the same rows in memory (no parsing, no output): the floor under replay_s.
double core_only_s(std::size_t rows, dr_pose_t& pose) {
    dr_config_t cfg{};
    dr_config_init(&cfg, 1600);
    dr_pose_reset(&pose);
    double total = 0.0;
    const std::size_t chunk = 1u << 17;
    for (std::size_t base = 0; base < rows; base += chunk) {
        const auto samples = dr_avr::curvy(0x7e9u + base, std::min(chunk, rows - base), 1600);
        const auto t0 = std::chrono::steady_clock::now();
        for (const auto& s : samples) {
            const dr_mouse_counts_t l{s.left_dx, s.left_dy};
            const dr_mouse_counts_t r{s.right_dx, s.right_dy};
            dr_step_report_t rep;
            dr_step(&cfg, &pose, &l, &r, &rep);
        }
        total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return total;
}

// What a parse of the trace's data rows must find: checks that the parse floor below really read every field.
struct RowSums {
    std::uint64_t rows = 0;
    std::uint64_t seq = 0;     // sum of the seq column
    std::int64_t counts = 0;   // sum of (k + 1) * count for the four count columns k = 0..3 (catches a swap)
    RowSums& operator+=(const RowSums& o) {
        rows += o.rows;
        seq += o.seq;
        counts += o.counts;
        return *this;
    }
    bool operator==(const RowSums&) const = default;
};

// Writes the trace: a curvy drive (the 8-bit benchmark's generator) at D = 1600, 400 cpi, 100 Hz.
bool write_trace(const std::string& path, std::size_t rows, RowSums& sums) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return false;
    std::fputs("# format=dr_trace_v1\n# baseline_counts=1600\n# cpi=400\n# sample_hz=100\n"
               "# source=tools/bench/bench_replay (curvy drive, seed 0x7e9)\n"
               "seq,left_dx,left_dy,right_dx,right_dy\n",
               f);
    std::vector<char> buf;
    buf.reserve(1u << 22);
    const std::size_t chunk = 1u << 17;
    for (std::size_t base = 0; base < rows; base += chunk) {
        const std::size_t n = std::min(chunk, rows - base);
        const auto samples = dr_avr::curvy(0x7e9u + base, n, 1600);
        buf.clear();
        char tmp[24];
        auto put = [&](long long v, char end) {
            auto [p, ec] = std::to_chars(tmp, tmp + sizeof tmp, v);
            (void)ec;
            buf.insert(buf.end(), tmp, p);
            buf.push_back(end);
        };
        for (std::size_t i = 0; i < n; ++i) {
            const auto& s = samples[i];
            put(static_cast<long long>(base + i), ',');
            put(s.left_dx, ',');
            put(s.left_dy, ',');
            put(s.right_dx, ',');
            put(s.right_dy, '\n');
            sums.rows += 1;
            sums.seq += base + i;
            sums.counts += s.left_dx + 2 * s.left_dy + 3 * s.right_dx + 4 * s.right_dy;
        }
        if (std::fwrite(buf.data(), 1, buf.size(), f) != buf.size()) {
            std::fclose(f);
            return false;
        }
    }
    // written back before any timing: the kernel's writeback of ~180 MB of dirty pages would otherwise take a core
    // during the first runs
    const bool synced = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    return std::fclose(f) == 0 && synced;
}


// The data rows in [p, end) (seq,left_dx,left_dy,right_dx,right_dy, as write_trace writes them), parsed with the
// simplest scalar loop: digits until the separator, no range check, no error path.
RowSums parse_rows_plain(const char* p, const char* end) {
    RowSums r;
    while (p < end) {
        std::uint64_t seq = 0;
        while (*p != ',') seq = seq * 10 + static_cast<unsigned>(*p++ - '0');
        ++p;
        r.seq += seq;
        for (int k = 1; k <= 4; ++k) {
            const bool neg = *p == '-';
            p += neg;
            std::int64_t v = 0;
            while (static_cast<unsigned>(*p - '0') < 10u) v = v * 10 + (*p++ - '0');
            ++p;  // ',' or '\n'
            r.counts += k * (neg ? -v : v);
        }
        ++r.rows;
    }
    return r;
}

// A floor under any replay that parses the text: the file mapped (page cache) and its data rows parsed by
// parse_rows_plain on `threads` threads, each from a line boundary. Returns the wall time; `sums` gets what it read.
double plain_parse_s(const std::string& path, unsigned threads, RowSums& sums) {
    const auto t0 = std::chrono::steady_clock::now();
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd < 0 || ::fstat(fd, &st) != 0) return -1.0;
    const auto n = static_cast<std::size_t>(st.st_size);
    void* map = ::mmap(nullptr, n, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) return -1.0;
    const char* const base = static_cast<const char*>(map);
    const char* const file_end = base + n;
    static constexpr char kHeader[] = "right_dy\n";
    const char* body = std::search(base, file_end, kHeader, kHeader + sizeof kHeader - 1);
    if (body == file_end || file_end[-1] != '\n') {
        ::munmap(map, n);
        return -1.0;
    }
    body += sizeof kHeader - 1;
    std::vector<const char*> cut(threads + 1, file_end);
    cut[0] = body;
    for (unsigned t = 1; t < threads; ++t) {
        const char* q = body + (file_end - body) * static_cast<std::ptrdiff_t>(t) / static_cast<std::ptrdiff_t>(threads);
        q = std::find(q, file_end, '\n');
        cut[t] = q == file_end ? file_end : q + 1;
    }
    std::vector<RowSums> part(threads);
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back([&, t] { part[t] = parse_rows_plain(cut[t], cut[t + 1]); });
    part[0] = parse_rows_plain(cut[0], cut[1]);
    for (auto& th : pool) th.join();
    ::munmap(map, n);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sums = RowSums{};
    for (const auto& p : part) sums += p;
    return s;
}

double best_plain_parse_s(const std::string& path, unsigned threads, int repeat, const RowSums& want) {
    double best = 1e300;
    for (int i = 0; i < repeat; ++i) {
        RowSums got;
        const double t = plain_parse_s(path, threads, got);
        if (t < 0 || !(got == want)) {
            std::fprintf(stderr, "bench_replay: the plain parse on %u thread(s) did not read the rows that were written\n", threads);
            std::exit(1);
        }
        best = std::min(best, t);
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_replay DRTOOL [--rows N] [--repeat R] [--file PATH] [--keep]\n");
        return 2;
    }
    const std::string drtool = argv[1];
    std::size_t rows = 10'000'000;
    int repeat = 7;
    bool keep = false;
    std::string path = (std::filesystem::temp_directory_path() / ("dr_bench_replay_" + std::to_string(getpid()) + ".csv")).string();
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--keep") {
            keep = true;
            continue;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "bench_replay: %s needs a value\n", a.c_str());
            return 2;
        }
        if (a == "--rows") rows = std::strtoull(argv[++i], nullptr, 10);
        else if (a == "--repeat") repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--file") path = argv[++i];
        else {
            std::fprintf(stderr, "bench_replay: unknown option %s\n", a.c_str());
            return 2;
        }
    }
    const auto t0 = std::chrono::steady_clock::now();
    RowSums written;
    if (!write_trace(path, rows, written)) {
        std::fprintf(stderr, "bench_replay: %s: cannot write the trace\n", path.c_str());
        return 1;
    }
    const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto bytes = std::filesystem::file_size(path);
    std::printf("# trace: %s, %zu rows, %.1f MB (written in %.2f s); best of %d runs after a warm-up read\n", path.c_str(), rows,
                static_cast<double>(bytes) / 1e6, gen_s, repeat);
    std::fflush(stdout);
    timed_run({"cat", path});  // warm the page cache
    // The summary line of `drtool replay FILE` (the parallel replay where the file allows it) must be the sequential
    // replay's, byte for byte; and the path it took is printed, so that a fallback cannot pass for the fast path.
    const auto [summary, shown] = output_of({{drtool, "replay", path}, {"DRTOOL_REPLAY_SHOW_PATH=1"}}, path);
    const std::string summary_seq = output_of({{drtool, "replay", path}, {"DRTOOL_REPLAY_SEQUENTIAL=1"}}, path).first;
    const std::string taken = shown.substr(0, shown.find('\n'));  // "drtool: replay: parallel" or "...: sequential (why)"
    std::printf("# %s; summary %s the sequential replay's\n", taken.c_str(), summary == summary_seq ? "identical to" : "DIFFERS from");
    std::fflush(stdout);
    const std::vector<double> t = best_of({{{"wc", "-l", path}, {}}, {{drtool, "replay", path}, {}}}, repeat);
    const double wc = t[0], replay = t[1];
    const std::vector<double> t3 = best_of({{{drtool, "replay", path}, {"DRTOOL_REPLAY_SEQUENTIAL=1"}},
                                            {{drtool, "replay", path, "-o", "/dev/null"}, {}}},
                                           std::min(repeat, 3));
    const double replay_seq = t3[0], replay_devnull = t3[1];
    std::printf("wc_l_s=%.3f\n", wc);
    std::printf("replay_s=%.3f\n", replay);
    std::printf("ratio=%.2f\n", replay / wc);
    std::printf("replay_sequential_s=%.3f\n", replay_seq);
    std::printf("ratio_sequential=%.2f\n", replay_seq / wc);
    std::printf("replay_devnull_s=%.3f\n", replay_devnull);
    std::printf("ratio_devnull=%.2f\n", replay_devnull / wc);
    dr_pose_t pose{};
    double core = 1e300;
    for (int i = 0; i < repeat; ++i) core = std::min(core, core_only_s(rows, pose));
    std::printf("# dr_step alone on the same rows in memory: %.3f s (%.1f ns per row; final x=%ld y=%ld counts)\n", core,
                core * 1e9 / static_cast<double>(rows), static_cast<long>(pose.x.counts), static_cast<long>(pose.y.counts));
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const double parse1 = best_plain_parse_s(path, 1, repeat, written);
    const double parse_all = best_plain_parse_s(path, cores, repeat, written);
    std::printf("parse_floor_1t_s=%.3f\n", parse1);
    std::printf("parse_floor_s=%.3f\n", parse_all);
    std::printf("ratio_parse_floor=%.2f\n", parse_all / wc);
    std::printf("# plain scalar parse of the same file's integers (mapped from the page cache; no checks, no core, no output):"
                " 1 thread %.3f s, %u threads %.3f s (%.1f ns per row per thread)\n",
                parse1, cores, parse_all, parse_all * 1e9 * cores / static_cast<double>(rows));
    std::printf("# rows/s: replay %.2f M, replay -o /dev/null %.2f M, wc -l %.2f M; target ratio <= 3: %s\n",
                static_cast<double>(rows) / replay / 1e6, static_cast<double>(rows) / replay_devnull / 1e6,
                static_cast<double>(rows) / wc / 1e6, (replay / wc <= 3.0) ? "met" : "MISSED");
    if (!keep) std::filesystem::remove(path);
    return 0;
}
