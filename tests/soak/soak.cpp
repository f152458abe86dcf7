// SPDX-License-Identifier: MIT
// soak: the firmware (firmware/app, unchanged) in the simulated world (tools/sim/world) for a long stretch of robot
// time, driven along a random path with random faults, then checked (docs/soak.md):
//   counts    every count a mouse sent whole is in the log line of its interval, unless that line flags the mouse
//             missing or lost (the line's counts are what the on-board pose stepped: the replay below proves it);
//   overflow  every overrun of the PS/2 driver's ISR ring shows as a lost/missing flag of that port, and every line
//             the serial log dropped shows as a gap in seq;
//   time      every line's t_us is the world's clock at the pass that took the sample, and the samples stay on the
//             firmware's 100 Hz grid of that clock: one grid step per line, a skipped step only when flagged late
//             and counted, never later than one pass after the deadline;
//   replay    `drtool replay --check-board` reproduces every line's on-board pose bit for bit;
//   commands  the garbage sent to the serial receiver changed nothing: every reply is a refusal, and the
//             calibration named in every metadata block is the one the run began with.
// Prints its figures; exits 1 (printing the seed) when a check fails, 2 on a usage error.
//   soak --drtool PATH [--robot-s S] [--seed N] [--log FILE] [--sabotage KIND]
// --sabotage breaks what one check reads (a count, a take's time, an overrun, a logged pose, a reply) so that the test suite
// can show that the check fails (tests/soak/CMakeLists.txt).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "firmware_world.hpp"
#include "run_command.hpp"

extern "C" {
#include "fw_app.h"
}

namespace {

constexpr std::uint64_t kSecond = 1000000;

struct Row {
    long long seq = 0, t_us = 0, ldx = 0, ldy = 0, rdx = 0, rdy = 0, flags = 0;
    std::uint64_t sample = 0;  // the firmware's sample number (seq unwrapped)
};

// The sample lines of the serial log; false (with the line) on a line that does not parse.
bool parse_log(const std::string& log, std::vector<Row>* rows, std::string* bad) {
    std::istringstream in(log);
    long long last_seq = -1;
    std::uint64_t sample = 0;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#' || line.rfind("seq,", 0) == 0) continue;
        Row r;
        if (std::sscanf(line.c_str(), "%lld,%lld,%lld,%lld,%lld,%lld,%lld", &r.seq, &r.t_us, &r.ldx, &r.ldy, &r.rdx,
                        &r.rdy, &r.flags) != 7) {
            *bad = line;
            return false;
        }
        if (last_seq >= 0) sample += static_cast<std::uint64_t>((r.seq - last_seq + 65536) % 65536);
        last_seq = r.seq;
        r.sample = sample;
        rows->push_back(r);
    }
    return true;
}

struct FaultCounts {
    std::map<std::string, unsigned> by_kind;
    void add(const std::string& k) { ++by_kind[k]; }
};

// The random path and faults, scheduled through the run. Faults come at random times, one every fault_mean_s on
// average; each is one of the kinds below, on a random mouse.
class Chaos {
  public:
    Chaos(fwsim::FirmwareWorld& w, std::uint64_t seed) : w_(w), rng_(seed) {}

    // Runs the world to end_us with a new path segment every 0.2..3 s and the faults.
    void run(std::uint64_t end_us, double fault_mean_s) {
        std::uint64_t next_segment = w_.now_us(), next_fault = w_.now_us() + exp_us(fault_mean_s);
        while (w_.now_us() < end_us) {
            const std::uint64_t t = std::min({next_segment, next_fault, end_us});
            w_.run_until_us(t);
            if (t == next_segment) {
                new_segment();
                next_segment = t + uniform_us(0.2, 3.0);
            }
            if (t == next_fault) {
                fault();
                next_fault = t + exp_us(fault_mean_s);
            }
        }
        w_.robot().set_body_velocity(0.0, 0.0);
    }
    const FaultCounts& faults() const { return faults_; }
    std::uint64_t longest_stall_us() const { return longest_stall_us_; }

  private:
    std::uint64_t uniform_us(double lo_s, double hi_s) {
        return static_cast<std::uint64_t>(std::uniform_real_distribution<double>(lo_s, hi_s)(rng_) * kSecond);
    }
    std::uint64_t exp_us(double mean_s) {
        return 1 + static_cast<std::uint64_t>(std::exponential_distribution<double>(1.0 / mean_s)(rng_) * kSecond);
    }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

    // Forward speed within the mice's 12 in/s (hardware.md §3), a turn rate up to 1.5 rad/s; now and then a stop.
    void new_segment() {
        if (pick(8) == 0) {
            w_.robot().set_body_velocity(0.0, 0.0);
            return;
        }
        std::uniform_real_distribution<double> v(-8.0, 12.0), om(-1.5, 1.5);
        w_.robot().set_body_velocity(v(rng_), om(rng_));
    }

    void fault() {
        const int p = pick(2);
        ps2sim::Ps2MouseEmulator& m = w_.mouse(p);
        switch (pick(11)) {
            case 0:
                if (!m.plugged()) break;  // (still out from an earlier unplug)
                m.unplug();
                w_.at(w_.now_us() + uniform_us(0.1, 2.0), [&m] { m.plug(); });
                faults_.add("unplug+replug");
                return;
            case 1:
                m.faults().parity_errors += 1 + pick(3);
                faults_.add("parity error");
                return;
            case 2:
                m.faults().flip_bits += 1;
                faults_.add("bit flip (parity of the original)");
                return;
            case 3:
                m.faults().missing_edges += 1;
                faults_.add("missing clock edge");
                return;
            case 4:
                m.faults().extra_edges += 1;
                faults_.add("extra clock edge");
                return;
            case 5: {
                std::vector<std::uint8_t> junk(static_cast<std::size_t>(1 + pick(32)));  // up to twice the PS/2 ring
                // bit 3 clear: none can start a movement packet (random bytes that form a valid packet are noise no
                // receiver can tell from motion, like a two-bit flip: not injected)
                for (auto& b : junk) b = static_cast<std::uint8_t>(pick(256) & ~0x08);
                m.send_unasked(junk);
                faults_.add("unasked bytes");
                return;
            }
            case 6:
                m.spontaneous_reset();
                faults_.add("spontaneous mouse reset");
                return;
            case 7:
                m.faults().stalls += 1;
                faults_.add("mouse stall mid-reply");
                return;
            case 8: {  // a slower or faster clock, within the spec's 10..16.7 kHz, and slow replies
                ps2sim::MouseConfig c = mouse_cfg_[p];
                c.clock_hz = static_cast<std::uint32_t>(10000 + pick(6701));
                mouse_cfg_[p] = c;
                m.set_config(c);
                m.faults().slow_reply_us = static_cast<std::uint64_t>(pick(3)) * 1000u;
                faults_.add("clock rate change");
                return;
            }
            case 9: {  // garbage on the board's serial receiver (docs/serial-protocol.md): noise, cut lines, bad commands
                std::string junk(static_cast<std::size_t>(1 + pick(64)), '\0');
                for (auto& c : junk) {
                    const int k = pick(8);
                    c = k == 0 ? '\n' : k == 1 ? '!' : static_cast<char>(pick(256));
                }
                w_.send_to_board(junk);
                faults_.add("serial RX garbage");
                return;
            }
            default: {  // a long main-loop pass: up to 4 sample periods
                const std::uint64_t us = 1000 + static_cast<std::uint64_t>(pick(40000));
                w_.stall_next_pass(us);
                longest_stall_us_ = std::max(longest_stall_us_, us);
                faults_.add("long main-loop pass");
                return;
            }
        }
    }

    fwsim::FirmwareWorld& w_;
    std::mt19937_64 rng_;
    FaultCounts faults_;
    ps2sim::MouseConfig mouse_cfg_[2];
    std::uint64_t longest_stall_us_ = 0;
};

struct Failures {
    unsigned n = 0;
    void fail(const std::string& check, const std::string& what) {
        if (++n <= 20) std::printf("soak: FAIL %s: %s\n", check.c_str(), what.c_str());
    }
};

struct CountFigures {
    long long sent = 0, corrupted = 0, clean = 0, flagged_sent = 0, flagged_logged = 0, in_flight = 0;
    long long mouse_dropped = 0;  // counts the mice themselves dropped (reset, unplug, 9-bit overflow)
    unsigned flagged_rows = 0;
};

long long abs_sum(long long a, long long b) { return std::llabs(a) + std::llabs(b); }

// What mouse p sent and logged around sample k (SOAK_TRACE set): the frames on the wire and the log lines.
void trace_interval(fwsim::FirmwareWorld& w, int p, std::uint64_t k, const std::vector<Row>& rows) {
    const auto& takes = w.takes();
    const std::uint64_t t0 = k >= 2 ? takes[k - 2].t_us : 0, t1 = k + 3 < takes.size() ? takes[k + 3].t_us : ~0ull;
    std::printf("trace: mouse %d, sample %llu, takes:", p, static_cast<unsigned long long>(k));
    for (std::uint64_t j = k >= 2 ? k - 2 : 0; j <= k + 1 && j < takes.size(); ++j)
        std::printf(" %llu", static_cast<unsigned long long>(takes[j].t_us));
    std::printf("\n");
    for (const auto& fr : w.mouse(p).log())
        if (fr.t_us >= t0 && fr.t_us <= t1)
            std::printf("trace:   %llu %c %02X%s%s\n", static_cast<unsigned long long>(fr.t_us), fr.dir, fr.byte,
                        fr.ok ? "" : " (fault)", fr.completed ? "" : " (cut)");
    for (const auto& pk : w.mouse(p).packets())
        if (pk.t_us >= t0 && pk.t_us <= t1)
            std::printf("trace:   packet %u at %llu: %d, %d\n", pk.latch, static_cast<unsigned long long>(pk.t_us),
                        pk.dx, pk.dy);
    for (const Row& r : rows)
        if (r.sample + 2 >= k && r.sample <= k + 1)
            std::printf("trace:   line seq %lld t %lld: L %lld, %lld R %lld, %lld flags 0x%llx\n", r.seq, r.t_us, r.ldx,
                        r.ldy, r.rdx, r.rdy, r.flags);
}

// Every count a mouse sent whole is in the log line of its interval unless that line flags the mouse.
// A packet's interval ends at the first take at or after its last byte; a resend (FE) counts once, at its last copy.
CountFigures check_counts(fwsim::FirmwareWorld& w, const std::vector<Row>& rows, Failures& f) {
    CountFigures c;
    std::vector<std::uint64_t> corrupted_at[2];  // per mouse: the intervals where a latch's every copy was corrupted
    const auto& takes = w.takes();
    for (int p = 0; p < 2; ++p) {
        // A latch's counts reached the firmware with its last clean copy; a latch with no clean copy never did.
        std::map<std::uint32_t, ps2sim::PacketRecord> last_clean, corrupted;
        for (const auto& pk : w.mouse(p).packets()) (pk.clean ? last_clean : corrupted)[pk.latch] = pk;
        std::map<std::uint64_t, std::pair<long long, long long>> sent_in;  // sample -> (dx, dy)
        auto interval_of = [&takes](std::uint64_t t_us) {                  // the first take at or after t_us
            return static_cast<std::uint64_t>(
                std::lower_bound(takes.begin(), takes.end(), t_us,
                                 [](const fwsim::SampleTake& t, std::uint64_t v) { return t.t_us < v; }) -
                takes.begin());
        };
        const std::uint64_t last_sample = rows.empty() ? 0 : rows.back().sample;
        for (const auto& [latch, pk] : last_clean) {
            c.sent += abs_sum(pk.dx, pk.dy);
            const std::uint64_t k = interval_of(pk.t_us);
            if (rows.empty() || k > last_sample) {
                c.in_flight += abs_sum(pk.dx, pk.dy);
                continue;
            }
            sent_in[k].first += pk.dx;
            sent_in[k].second += pk.dy;
        }
        for (const auto& [latch, pk] : corrupted) {
            if (last_clean.count(latch) != 0) continue;
            c.corrupted += abs_sum(pk.dx, pk.dy);
            corrupted_at[p].push_back(interval_of(pk.t_us));
        }
        const std::uint16_t side = static_cast<std::uint16_t>(p == 0 ? (FW_FLAG_LEFT_MISSING | FW_FLAG_LEFT_LOST)
                                                                     : (FW_FLAG_RIGHT_MISSING | FW_FLAG_RIGHT_LOST));
        for (const Row& r : rows) {
            const auto s = sent_in[r.sample];
            const long long dx = p == 0 ? r.ldx : r.rdx, dy = p == 0 ? r.ldy : r.rdy;
            if ((r.flags & side) != 0) {
                c.flagged_sent += abs_sum(s.first, s.second);
                c.flagged_logged += abs_sum(dx, dy);
                ++c.flagged_rows;
            } else if (dx != s.first || dy != s.second) {
                if (std::getenv("SOAK_TRACE") != nullptr) trace_interval(w, p, r.sample, rows);
                f.fail("counts", "seq " + std::to_string(r.seq) + " mouse " + std::to_string(p) + ": sent (" +
                                     std::to_string(s.first) + ", " + std::to_string(s.second) + "), logged (" +
                                     std::to_string(dx) + ", " + std::to_string(dy) + ") and not flagged");
            } else {
                c.clean += abs_sum(dx, dy);
            }
        }
        // A packet the firmware never got clean: the line of its interval or of a neighbour flags the mouse.
        std::map<std::uint64_t, long long> flags_of;
        for (const Row& r : rows) flags_of[r.sample] = r.flags;
        for (const std::uint64_t k : corrupted_at[p]) {
            if (k > last_sample) continue;
            bool flagged = false;
            for (std::uint64_t s = k == 0 ? 0 : k - 1; s <= k + 1; ++s)
                flagged = flagged || (flags_of.count(s) && (flags_of[s] & side) != 0);
            if (!flagged)
                f.fail("counts", "mouse " + std::to_string(p) + ": a packet sent only corrupted near sample " +
                                     std::to_string(k) + ", no line flags it");
        }
        c.mouse_dropped += std::llabs(w.mouse(p).dropped_dx()) + std::llabs(w.mouse(p).dropped_dy());
    }
    return c;
}

struct OverflowFigures {
    unsigned ps2_overruns = 0, log_lines_dropped = 0, seq_gaps = 0;
};

OverflowFigures check_overflows(const fwsim::FirmwareWorld& w, const std::vector<fwsim::SampleTake>& takes,
                                const std::vector<Row>& rows, Failures& f) {
    OverflowFigures o;
    std::map<std::uint64_t, const Row*> by_sample;
    for (const Row& r : rows) by_sample[r.sample] = &r;
    for (int p = 0; p < 2; ++p) {
        const long long side =
            p == 0 ? (FW_FLAG_LEFT_MISSING | FW_FLAG_LEFT_LOST) : (FW_FLAG_RIGHT_MISSING | FW_FLAG_RIGHT_LOST);
        for (std::size_t k = 0; k < takes.size(); ++k) {
            const unsigned before = k == 0 ? 0u : takes[k - 1].ps2_fifo_overruns[p];
            const unsigned now = takes[k].ps2_fifo_overruns[p];
            if (now == before) continue;
            o.ps2_overruns += now - before;
            // the overrun's bytes belong to this interval's poll, or (still in the ring at the take) to the next one's
            bool flagged = false;
            for (std::uint64_t s = k; s <= k + 1; ++s)
                flagged = flagged || (by_sample.count(s) && (by_sample[s]->flags & side) != 0);
            if (!flagged)
                f.fail("overflow", "PS/2 ring overrun on port " + std::to_string(p) + " at sample " +
                                       std::to_string(k) + " not flagged");
        }
    }
    for (std::size_t i = 1; i < rows.size(); ++i)
        o.seq_gaps += static_cast<unsigned>(rows[i].sample - rows[i - 1].sample - 1);
    o.log_lines_dropped = static_cast<unsigned>(w.stats().log_lines_dropped);
    // lines dropped after the last line that got out show no gap yet
    const std::uint64_t after_last = rows.empty() ? 0 : takes.size() - 1 - rows.back().sample;
    if (o.seq_gaps > o.log_lines_dropped || o.log_lines_dropped - o.seq_gaps > after_last)
        f.fail("overflow", "the log dropped " + std::to_string(o.log_lines_dropped) + " lines, seq shows " +
                               std::to_string(o.seq_gaps));
    return o;
}

struct TimeFigures {
    std::uint64_t max_after_deadline_us = 0, late_periods = 0, firmware_late = 0;
};

// Each line's t_us is the world's clock at its take, on the firmware's grid: one step per line, more only when the
// line is flagged late (and the firmware counted the skipped periods), never more than bound_us after the deadline.
TimeFigures check_time(const fwsim::FirmwareWorld& w, const std::vector<fwsim::SampleTake>& takes,
                       const std::vector<Row>& rows, std::uint64_t bound_us, Failures& f) {
    TimeFigures t;
    const std::uint64_t period = FW_SAMPLE_PERIOD_US, first = w.first_deadline_us();
    std::uint64_t prev_grid = 0;
    for (std::size_t k = 0; k < takes.size(); ++k) {
        const std::uint64_t at = takes[k].t_us;
        if (at < first) {
            f.fail("time", "take " + std::to_string(k) + " before the first deadline");
            continue;
        }
        const std::uint64_t grid = (at - first) / period, after = (at - first) % period;
        t.max_after_deadline_us = std::max(t.max_after_deadline_us, after);
        if (after > bound_us)
            f.fail("time", "take " + std::to_string(k) + " " + std::to_string(after) + " us after its deadline");
        const std::uint64_t step = grid - prev_grid;  // (the first deadline, grid step 0, starts the first interval)
        if (step == 0) f.fail("time", "take " + std::to_string(k) + " on the grid step of the previous one");
        if (step > 1) t.late_periods += step - 1;
        prev_grid = grid;
    }
    for (const Row& r : rows) {
        if (r.sample >= takes.size()) {
            f.fail("time", "seq " + std::to_string(r.seq) + ": a line without a take");
            continue;
        }
        const std::uint64_t at = takes[r.sample].t_us;
        if (static_cast<std::uint32_t>(at) != static_cast<std::uint32_t>(r.t_us))
            f.fail("time", "seq " + std::to_string(r.seq) + ": t_us " + std::to_string(r.t_us) + ", world " +
                               std::to_string(at));
        const std::uint64_t grid = (at - first) / period;
        const std::uint64_t prev = r.sample == 0 ? 1 : (takes[r.sample - 1].t_us - first) / period + 1;
        const bool late = (r.flags & FW_FLAG_LATE) != 0;
        if ((grid > prev) != late)
            f.fail("time", "seq " + std::to_string(r.seq) + ": " + std::to_string(grid - prev) +
                               " periods skipped, late flag " + (late ? "set" : "clear"));
    }
    t.firmware_late = w.stats().late_samples;
    if (t.firmware_late != t.late_periods)
        f.fail("time", "the firmware counted " + std::to_string(t.firmware_late) + " late periods, the grid shows " +
                           std::to_string(t.late_periods));
    return t;
}

// 5. Serial RX garbage changed nothing: every reply the board wrote (a "#>" line, docs/serial-protocol.md) is a
// refusal, and every metadata block names the calibration the run began with. Returns the replies by reason.
std::map<std::string, unsigned> check_commands(const std::string& log, Failures& f) {
    std::map<std::string, unsigned> refused;
    std::string calibration;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("#>", 0) == 0) {
            if (line.rfind("#>err,", 0) != 0) {
                f.fail("commands", "garbage was accepted: '" + line + "'");
                continue;
            }
            ++refused[line.substr(6, line.find(',', 6) - 6)];
        } else if (line.rfind("# calibration=", 0) == 0) {
            if (calibration.empty()) calibration = line;
            if (line != calibration)
                f.fail("commands", "the calibration changed: '" + line + "' after '" + calibration + "'");
        }
    }
    return refused;
}

// `drtool replay --check-board` on the log: every line's on-board pose bit for bit.
std::string check_replay(const std::string& drtool, const std::string& log, std::size_t lines, const std::string& path,
                         Failures& f) {
    std::ofstream(path) << log;
    const drtest::CommandResult r = drtest::run_command(drtool + " replay --check-board " + path + " 2>&1");
    const std::string want = "board pose " + std::to_string(lines) + "/" + std::to_string(lines) + " bit-identical";
    if (r.code != 0 || r.out.find(want) == std::string::npos)
        f.fail("replay", "exit " + std::to_string(r.code) + ": " + r.out);
    const std::size_t at = r.out.find("board pose ");
    return at == std::string::npos ? "(no board pose line)" : r.out.substr(at, r.out.find_first_of(";\n", at) - at);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"soak: the firmware in the simulated world, with random paths and faults, then checked"};
    std::string drtool, log_path, sabotage;
    double robot_s = 60.0, fault_mean_s = 1.0;
    std::uint64_t seed = 1;
    app.add_option("--drtool", drtool, "drtool's path (for replay --check-board)")->required();
    app.add_option("--robot-s", robot_s, "Robot time to drive after the mice are up, seconds")
        ->check(CLI::Range(1.0, 7200.0));
    app.add_option("--seed", seed, "Seed of the path and the faults");
    app.add_option("--fault-mean-s", fault_mean_s, "Mean time between faults, seconds")
        ->check(CLI::Range(0.05, 3600.0));
    app.add_option("--log", log_path, "Where to write the serial log (default: soak_log.csv in the working directory)");
    app.add_option("--sabotage", sabotage,
                   "Break what one check reads: counts, overflow, time, replay or commands (the check must fail)")
        ->check(CLI::IsMember({"counts", "overflow", "time", "replay", "commands"}));
    CLI11_PARSE(app, argc, argv);
    if (log_path.empty()) log_path = "soak_log.csv";

    const auto wall0 = std::chrono::steady_clock::now();
    fwsim::WorldConfig cfg;
    cfg.drive_from_pwm = false;  // the random path moves the robot
    cfg.seed = seed;
    fwsim::FirmwareWorld w(cfg);
    Failures f;
    if (!w.run_until_mice_ready()) f.fail("start", "the mice did not come up");
    const std::uint64_t t_start = w.now_us();
    Chaos chaos(w, seed);
    chaos.run(t_start + static_cast<std::uint64_t>(robot_s * kSecond), fault_mean_s);
    for (int p = 0; p < 2; ++p)
        if (!w.mouse(p).plugged()) w.mouse(p).plug();
    w.run_until_us(w.now_us() + 3 * kSecond);  // a replugged mouse comes back; the last replies land

    std::vector<Row> rows;
    std::string bad;
    std::string log = w.serial_log();
    if (!parse_log(log, &rows, &bad)) f.fail("log", "unparsable line: " + bad);
    // The sabotages: each breaks what one check reads.
    if (sabotage == "counts") {  // one count of a clean line vanishes
        for (Row& r : rows)
            if (r.ldy != 0 && (r.flags & (FW_FLAG_LEFT_MISSING | FW_FLAG_LEFT_LOST)) == 0) {
                r.ldy -= r.ldy > 0 ? 1 : -1;
                break;
            }
    } else if (sabotage == "replay") {  // one logged heading differs in its last digit
        const std::size_t at = log.rfind(",", log.rfind(",", log.size() - 2) - 1);
        log[at - 1] = log[at - 1] == '0' ? '1' : '0';
    }
    const std::uint64_t bound_us = cfg.sample_pass_us + cfg.lcd_pass_us + chaos.longest_stall_us() + 2 * cfg.pass_us;
    CountFigures counts = check_counts(w, rows, f);
    std::vector<fwsim::SampleTake> takes = w.takes();
    if (sabotage == "overflow") {  // a PS/2 ring overrun on the left port in the middle of the run, on clean lines
        for (std::size_t k = takes.size() / 2; k < takes.size(); ++k) ++takes[k].ps2_fifo_overruns[0];
        for (Row& r : rows)
            if (r.sample + 1 >= takes.size() / 2 && r.sample <= takes.size() / 2 + 1)
                r.flags &= ~static_cast<long long>(FW_FLAG_LEFT_MISSING | FW_FLAG_LEFT_LOST);
    } else if (sabotage ==
               "time") {  // the world's clock gains 1 us in 10,000 against the firmware's from the middle on
        for (std::size_t k = takes.size() / 2; k < takes.size(); ++k)
            takes[k].t_us += (takes[k].t_us - takes[takes.size() / 2].t_us) / 10000;
    }
    OverflowFigures ovf = check_overflows(w, takes, rows, f);
    TimeFigures tim = check_time(w, takes, rows, bound_us, f);
    const std::string replay = check_replay(drtool, log, rows.size(), log_path, f);
    std::string log_replies = log;
    if (sabotage == "commands") {  // one refusal becomes an acceptance
        const std::size_t at = log_replies.find("#>err,");
        if (at == std::string::npos) {
            log_replies += "#>ok,clear,00\n";
        } else {
            log_replies.replace(at, 6, "#>ok,");
        }
    }
    const std::map<std::string, unsigned> refused = check_commands(log_replies, f);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    std::printf("soak: seed %llu, %.1f s of robot time (%.1f s driven with faults), %zu log lines, wall %.1f s\n",
                static_cast<unsigned long long>(seed), static_cast<double>(w.now_us()) / kSecond, robot_s, rows.size(),
                wall_s);
    unsigned total = 0;
    for (const auto& [k, n] : chaos.faults().by_kind) total += n;
    std::printf("soak: faults injected %u:", total);
    for (const auto& [k, n] : chaos.faults().by_kind) std::printf(" %s %u;", k.c_str(), n);
    std::printf("\n");
    std::printf(
        "soak: counts (|dx|+|dy|, both mice) sent whole %lld (and %lld only in corrupted copies, all flagged) = in "
        "clean lines %lld + in %u flagged lines %lld "
        "(logged there %lld) + in flight at the end %lld; dropped inside the mice %lld\n",
        counts.sent, counts.corrupted, counts.clean, counts.flagged_rows, counts.flagged_sent, counts.flagged_logged,
        counts.in_flight, counts.mouse_dropped);
    std::printf("soak: PS/2 ring overruns %u (all flagged); log lines dropped %u, seq gaps %u\n", ovf.ps2_overruns,
                ovf.log_lines_dropped, ovf.seq_gaps);
    std::printf(
        "soak: time: every t_us the world's clock; latest take %llu us after its deadline (bound %llu); "
        "late periods %llu (firmware counted %llu)\n",
        static_cast<unsigned long long>(tim.max_after_deadline_us), static_cast<unsigned long long>(bound_us),
        static_cast<unsigned long long>(tim.late_periods), static_cast<unsigned long long>(tim.firmware_late));
    std::printf("soak: replay: %s\n", replay.c_str());
    unsigned n_refused = 0;
    for (const auto& [k, n] : refused) n_refused += n;
    std::printf("soak: serial commands: %u garbled lines refused (", n_refused);
    for (const auto& [k, n] : refused) std::printf(" %s %u;", k.c_str(), n);
    std::printf(" ), the calibration unchanged\n");
    if (f.n != 0) {
        std::printf("soak: %u check(s) FAILED (seed %llu; rerun: soak --seed %llu --robot-s %g)\n", f.n,
                    static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed), robot_s);
        return 1;
    }
    std::printf("soak: all checks passed\n");
    return 0;
}
