// SPDX-License-Identifier: MIT
#include "firmware_world.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <sstream>
#include <stdexcept>

#include "hal_host.hpp"
#include "lcd_model.hpp"
#include "format_into.hpp"
#include "units.hpp"

extern "C" {
#include "fw_app.h"
#include "fw_app_cmd.h" /* fw_app_store_writes, fw_app_store_failures */
#include "fw_board_config.h"
#include "fw_timing.h"
#include "hal_board.h"
#include "hal_ps2_host.h"
#include "hal_time.h"
}

namespace fwsim {

std::uint16_t firmware_baseline_counts() { return static_cast<std::uint16_t>(FW_BASELINE_COUNTS); }
std::uint16_t firmware_cpi() { return static_cast<std::uint16_t>(FW_MOUSE_CPI); }
std::uint32_t firmware_sample_period_us() { return static_cast<std::uint32_t>(FW_SAMPLE_PERIOD_US); }

drsim::Pose2 relative_pose(const drsim::Pose2& origin, const drsim::Pose2& pose) {
    const double dx = pose.x_in - origin.x_in, dy = pose.y_in - origin.y_in;
    const double c = std::cos(origin.theta_rad), s = std::sin(origin.theta_rad);
    return drsim::Pose2{c * dx + s * dy, -s * dx + c * dy, pose.theta_rad - origin.theta_rad};
}

double truth_theta_deg(const drsim::Pose2& pose) { return drtool::wrap_deg(pose.theta_rad * 180.0 / drsim::kPi); }

namespace {
bool g_world_alive = false;
}

struct FirmwareWorld::Impl {
    WorldConfig cfg;
    fw_app_t app{};
    std::unique_ptr<drsim::Robot> robot;
    std::unique_ptr<ps2sim::Ps2MouseEmulator> emu[2];
    drsim::CountQuantizer quant[2][2];
    lcdsim::Mcp23s17 expander{0};
    std::shared_ptr<eepromsim::Eeprom25lc256> eeprom;
    bool eeprom_selected = false, expander_selected = false;
    bool power_lost = false;
    std::multimap<std::uint64_t, std::function<void()>> schedule;
    std::deque<std::pair<std::uint64_t, std::uint8_t>> rx;  // bytes on their way to RX1: arrival (ns), byte
    // Hands over the received bytes that have arrived by now.
    void deliver_rx() {
        while (!rx.empty() && rx.front().first <= hal_host::now_ns()) {
            hal_host::uart_rx_arrived(rx.front().second);
            rx.pop_front();
        }
    }
    std::uint16_t duty_applied[2] = {0xFFFF, 0xFFFF};
    TruthSample last_latch{};
    std::uint64_t next_truth_us = 0;
    std::uint32_t samples_seen = 0;
    std::uint64_t last_sample_us = 0;
    WorldStats stats;
    // HAL call timing
    std::uint64_t last_hook_ns = 0;
    std::string last_hook_name;
    std::uint8_t buttons = 0;
    std::uint64_t stall_us = 0;  // extra CPU time of the next pass (stall_next_pass)
    std::uint64_t first_deadline_us = 0;
    bool in_pass = false;  // inside fw_app_step
    // Host Clock line per port as last seen, and since when (HAL time).
    std::uint8_t host_clock_low[2] = {0, 0};
    std::uint64_t host_clock_low_since_ns[2] = {0, 0};
    // Called where no time has passed since the last PS/2 pin call: a change of a host Clock line happened now.
    void watch_inhibits(std::uint64_t t_ns) {
        for (int p = 0; p < 2; ++p) {
            const std::uint8_t low = hal_ps2_host_port(static_cast<std::uint8_t>(p))->host_clock_low;
            if (low == host_clock_low[p]) continue;
            host_clock_low[p] = low;
            if (low != 0u) {
                host_clock_low_since_ns[p] = t_ns;
            } else {
                ++stats.ps2_inhibits[p];
                stats.min_ps2_inhibit_ns[p] = std::min(stats.min_ps2_inhibit_ns[p], t_ns - host_clock_low_since_ns[p]);
            }
        }
    }
};

namespace {

int g_isr_depth = 0;  // the PS/2 ISR (isr_trampoline) is running

void isr_trampoline(void* ctx, std::uint8_t port) {
    auto* app = static_cast<fw_app_t*>(ctx);
    ++g_isr_depth;
    fw_app_ps2_edge(app, port, hal_ps2_data_read(port),
                    static_cast<std::uint16_t>(hal_ps2_host_time_us()));  // Data as the vector reads it
    --g_isr_depth;
}

TruthSample truth_now(const drsim::Robot& r) {
    return {static_cast<std::uint64_t>(r.time_us()), r.true_pose(), r.distance_in()};
}

}  // namespace

FirmwareWorld::FirmwareWorld(WorldConfig cfg) : impl_(std::make_unique<Impl>()) {
    if (g_world_alive) throw std::logic_error("only one FirmwareWorld at a time (the firmware's HAL is global)");
    g_world_alive = true;
    Impl& w = *impl_;
    w.cfg = std::move(cfg);
    if (w.cfg.mice.empty()) w.cfg.mice = drsim::default_mice(FW_BASELINE_COUNTS, FW_MOUSE_CPI);
    if (w.cfg.mice.size() != 2) throw std::invalid_argument("the firmware world needs exactly two mice");
    w.robot = std::make_unique<drsim::Robot>(w.cfg.robot, w.cfg.mice, w.cfg.seed);

    hal_host::reset();
    hal_ps2_host_reset();
    if (!w.cfg.eeprom) w.cfg.eeprom = std::make_shared<eepromsim::Eeprom25lc256>(w.cfg.seed);
    w.eeprom = w.cfg.eeprom;
    w.eeprom->power_on();
    hal_host::set_spi_miso_idle(w.cfg.eeprom_missing_miso.value_or(0xFF));
    if (w.cfg.eeprom_missing_miso) {
        hal_host::set_spi_eeprom({});
    } else {
        hal_host::set_spi_eeprom([this](const hal_host::SpiEvent& e) {
            Impl& s = *impl_;
            using K = hal_host::SpiEvent::Kind;
            if (s.expander_selected) ++s.stats.spi_overlaps;
            if (e.kind == K::kSelect) s.eeprom_selected = true;
            if (e.kind == K::kDeselect) s.eeprom_selected = false;
            return s.eeprom->spi(e);
        });
    }
    hal_host::set_spi_sink([this](const hal_host::SpiEvent& e) {
        using K = hal_host::SpiEvent::Kind;
        auto& x = impl_->expander;
        if (impl_->eeprom_selected) ++impl_->stats.spi_overlaps;
        if (e.kind == K::kSelect) impl_->expander_selected = true;
        if (e.kind == K::kDeselect) impl_->expander_selected = false;
        switch (e.kind) {
            case K::kSelect: x.select(e.t_ns); break;
            case K::kByte: x.byte(e.byte, e.t_ns); break;
            case K::kDeselect: x.deselect(e.t_ns); break;
            case K::kResetAssert: x.reset(true, e.t_ns); break;
            case K::kResetRelease: x.reset(false, e.t_ns); break;
        }
    });
    hal_host::set_call_hook([this](const char* name) {
        Impl& s = *impl_;
        if (g_isr_depth != 0) return;  // an interrupt's HAL call (the UART's), not the main loop's
        const std::uint64_t t = hal_host::now_ns();
        s.watch_inhibits(t);  // a PS/2 pin call since the previous HAL call happened at t
        if (s.in_pass && g_isr_depth == 0 && s.cfg.main_hal_call_ns != 0) hal_host::advance_ns(s.cfg.main_hal_call_ns);
        // Virtual time only moves inside HAL calls during a pass: what passed since the previous
        // call's entry was spent in that call.
        if (!s.last_hook_name.empty() && t - s.last_hook_ns > s.stats.max_hal_call_ns) {
            s.stats.max_hal_call_ns = t - s.last_hook_ns;
            s.stats.max_hal_call_name = s.last_hook_name;
        }
        s.last_hook_ns = t;
        s.last_hook_name = name;
    });
    for (int p = 0; p < 2; ++p) {
        w.emu[p] = std::make_unique<ps2sim::Ps2MouseEmulator>(static_cast<std::uint8_t>(p), w.cfg.mouse_port[p]);
        w.emu[p]->set_motion_source([this, p](std::uint64_t t_us) {
            Impl& s = *impl_;
            s.robot->advance_to_us(static_cast<std::int64_t>(t_us));
            const drsim::MouseMotion m = s.robot->read_mouse(static_cast<std::size_t>(p));
            s.last_latch = truth_now(*s.robot);
            return ps2sim::Motion{s.quant[p][0].take(m.dx_counts), s.quant[p][1].take(m.dy_counts), 0};
        });
        hal_ps2_host_set_isr(static_cast<std::uint8_t>(p), isr_trampoline, &w.app);
    }
    // The UART's transmit interrupt, as main_pic18.c's hal_uart_tx_isr() (called by run_uart_tx_isr below).
    hal_host::set_uart_tx_isr([this] {
        ++g_isr_depth;
        fw_log_tx_isr(&impl_->app.log);
        --g_isr_depth;
    });
    // Power-on is at time 0 and the main loop's first pass too: the initialisation's SPI bytes (the calibration store's
    // three slot reads, about 0.4 ms on the chip: docs/firmware.md) take no virtual time, as nothing runs meanwhile.
    hal_host::set_spi_byte_ns(0u);
    hal_board_init();
    if (fw_app_init(&w.app, hal_time_us()) != DR_CONFIG_OK) {
        throw std::runtime_error("fw_app_init: the core refused the firmware's baseline (dr_config_init)");
    }
    hal_host::set_spi_byte_ns(w.cfg.model_spi_time ? static_cast<std::uint32_t>(FW_SPI_BYTE_NS) : 0u);
    hal_board_watchdog_enable();
    w.first_deadline_us = w.app.next_sample_us;  // < 2^32: power-on is at time 0
    w.last_latch = truth_now(*w.robot);
    truth_.push_back(w.last_latch);
    w.next_truth_us = w.cfg.truth_every_us;
}

FirmwareWorld::~FirmwareWorld() {
    hal_host::set_call_hook({});
    hal_host::set_spi_sink({});
    hal_host::set_spi_eeprom({});
    hal_host::set_spi_miso_idle(0xFF);
    hal_host::set_uart_tx_isr({});
    hal_host::set_uart_sink({});
    for (int p = 0; p < 2; ++p) hal_ps2_host_set_isr(static_cast<std::uint8_t>(p), nullptr, nullptr);
    impl_->emu[0].reset();
    impl_->emu[1].reset();
    g_world_alive = false;
}

std::uint64_t FirmwareWorld::now_us() const { return hal_host::now_ns() / 1000u; }

void FirmwareWorld::at(std::uint64_t t_us, std::function<void()> action) {
    if (t_us < now_us()) throw std::invalid_argument("FirmwareWorld::at: time in the past");
    impl_->schedule.emplace(t_us, std::move(action));
}

void FirmwareWorld::press_buttons(std::uint8_t mask, std::uint64_t hold_us) {
    impl_->buttons = static_cast<std::uint8_t>(impl_->buttons | mask);
    hal_host::set_buttons(impl_->buttons);
    at(now_us() + hold_us, [this, mask] {
        impl_->buttons = static_cast<std::uint8_t>(impl_->buttons & ~mask);
        hal_host::set_buttons(impl_->buttons);
    });
}

void FirmwareWorld::send_to_board(const std::string& bytes) {
    auto& rx = impl_->rx;
    std::uint64_t t = std::max(hal_host::now_ns(), rx.empty() ? 0 : rx.back().first);
    for (const char c : bytes) {
        t += FW_UART_BYTE_NS;
        rx.emplace_back(t, static_cast<std::uint8_t>(c));
    }
}

ps2sim::Ps2MouseEmulator& FirmwareWorld::mouse(int port) { return *impl_->emu[port & 1]; }
drsim::Robot& FirmwareWorld::robot() { return *impl_->robot; }

bool FirmwareWorld::power_lost() const { return impl_->power_lost; }
eepromsim::Eeprom25lc256& FirmwareWorld::eeprom() { return *impl_->eeprom; }
std::uint16_t FirmwareWorld::eeprom_writes() const { return fw_app_store_writes(); }
std::uint16_t FirmwareWorld::eeprom_failures() const { return fw_app_store_failures(); }

void FirmwareWorld::run_until_us(std::uint64_t end_us) {
    Impl& w = *impl_;
    if (w.power_lost) return;
    while (now_us() < end_us) {
        // A power cut the EEPROM model has reached: what the UART sent before it went out; nothing runs after it.
        w.eeprom->advance_to(hal_host::now_ns());
        if (!w.eeprom->powered()) {
            hal_host::run_uart_tx_isr(std::min(hal_host::now_ns(), *w.eeprom->power_cut_ns()));
            w.power_lost = true;
            return;
        }
        hal_host::run_uart_tx_isr(hal_host::now_ns());  // the bytes the transmit interrupt sent until now
        w.deliver_rx();
        const std::uint64_t t0_ns = hal_host::now_ns();
        const std::uint64_t t0_us = t0_ns / 1000u;
        // Scheduled actions due now.
        while (!w.schedule.empty() && w.schedule.begin()->first <= t0_us) {
            auto fn = std::move(w.schedule.begin()->second);
            w.schedule.erase(w.schedule.begin());
            fn();
        }
        // The motors follow the PWM.
        const std::uint16_t dl = hal_host::pwm_duty_permille(0), dr = hal_host::pwm_duty_permille(1);
        if (w.cfg.drive_from_pwm && (dl != w.duty_applied[0] || dr != w.duty_applied[1])) {
            w.robot->advance_to_us(static_cast<std::int64_t>(t0_us));
            w.robot->set_duties_permille(dl, dr);
            w.duty_applied[0] = dl;
            w.duty_applied[1] = dr;
        }
        // One main-loop pass (as main_pic18.c does).
        w.last_hook_name.clear();
        w.last_hook_ns = t0_ns;
        const std::uint32_t pass_now_us = hal_time_us();
        const std::uint16_t lcd_refreshes = w.app.lcd_refreshes;
        const std::uint32_t taken_us = w.app.pending_t_us;
        w.in_pass = true;
        fw_app_step(&w.app, pass_now_us);
        w.in_pass = false;
        if (w.app.pending_t_us != taken_us) {  // this pass took a sample (its time is the pass's now_us)
            SampleTake take{t0_us, {0, 0}};
            for (std::uint8_t p = 0; p < 2; ++p)
                take.ps2_fifo_overruns[p] = ps2_driver_stats(&w.app.ps2, p)->fifo_overruns;
            takes_.push_back(take);
        }
        w.watch_inhibits(hal_host::now_ns());
        hal_board_watchdog_kick();
        // The pass's computation, as the PIC18 spends it.
        std::uint64_t charged_us = 0;
        if (w.app.samples != w.samples_seen) charged_us += w.cfg.sample_pass_us;
        if (w.app.lcd_refreshes != lcd_refreshes) charged_us += w.cfg.lcd_pass_us;
        charged_us += w.stall_us;
        w.stall_us = 0;
        hal_host::advance_us(charged_us);
        const std::uint64_t t1_ns = hal_host::now_ns();
        ++w.stats.passes;
        w.stats.max_pass_hal_ns = std::max(w.stats.max_pass_hal_ns, t1_ns - t0_ns - charged_us * 1000u);
        if (w.app.samples != w.samples_seen) {
            w.samples_seen = w.app.samples;
            truth_at_samples_.push_back(w.last_latch);
            if (w.stats.samples > 0)
                w.stats.max_sample_gap_us = std::max(w.stats.max_sample_gap_us, t0_us - w.last_sample_us);
            w.last_sample_us = t0_us;
            ++w.stats.samples;
        }
        // The next moment anything happens.
        std::uint64_t now = t1_ns / 1000u;
        std::uint64_t next;
        if (fw_app_busy(&w.app) != 0u) {
            next = now + w.cfg.pass_us;
        } else {
            const auto now32 = static_cast<std::uint32_t>(now);
            next = now + static_cast<std::uint32_t>(fw_app_next_deadline_us(&w.app, now32) - now32);
        }
        for (auto& e : w.emu) next = std::min(next, std::max(now, e->next_event_us()));
        if (!w.schedule.empty()) next = std::min(next, std::max(now, w.schedule.begin()->first));
        if (!w.rx.empty()) next = std::min(next, std::max(now, (w.rx.front().first + 999u) / 1000u));
        next = std::min(next, std::max(now, end_us));
        next = std::max(next, now + 1);  // always progress
        // Emulator events in time order up to next; each may call the ISR (with its own time stamp).
        for (;;) {
            std::uint64_t e = std::min(w.emu[0]->next_event_us(), w.emu[1]->next_event_us());
            if (e > next) break;
            e = std::max(e, now);
            if (e * 1000u > hal_host::now_ns()) hal_host::set_time_ns(e * 1000u);
            w.robot->advance_to_us(static_cast<std::int64_t>(e));
            w.emu[0]->advance_to(e);
            w.emu[1]->advance_to(e);
            if (e == next) break;
        }
        if (next * 1000u > hal_host::now_ns()) hal_host::set_time_ns(next * 1000u);
        w.robot->advance_to_us(static_cast<std::int64_t>(next));
        // The mice's clocks too: a line the firmware changes in the next pass is seen at that pass's time, not at
        // the time of the mouse's last event (an idle mouse's clock stood still, so a host inhibit that lasted
        // 14 ms of a long pass measured 1 us, and the mouse answered it "in the past").
        w.emu[0]->advance_to(next);
        w.emu[1]->advance_to(next);
        while (w.next_truth_us <= next) {
            truth_.push_back(truth_now(*w.robot));
            w.next_truth_us += w.cfg.truth_every_us;
        }
    }
    hal_host::run_uart_tx_isr(hal_host::now_ns());
    w.deliver_rx();
}

const std::string& FirmwareWorld::serial_log() const { return hal_host::uart_output(); }

std::vector<LcdFrame> FirmwareWorld::lcd_frames() const {
    std::vector<LcdFrame> out;
    for (const auto& c : impl_->expander.lcd().changes())
        out.push_back({c.t_ns / 1000u, lcdsim::text(c.line0), lcdsim::text(c.line1)});
    return out;
}

LcdFrame FirmwareWorld::lcd_now() const {
    const auto& lcd = impl_->expander.lcd();
    return {now_us(), lcdsim::text(lcd.line(0)), lcdsim::text(lcd.line(1))};
}

std::uint16_t FirmwareWorld::pwm_permille(int channel) const { return hal_host::pwm_duty_permille(channel); }
bool FirmwareWorld::path_done() const { return impl_->app.path.state == static_cast<std::uint8_t>(FW_PATH_DONE); }
bool FirmwareWorld::mice_ready() const {
    for (std::uint8_t p = 0; p < 2; ++p) {
        const ps2_port_status_t st = ps2_driver_port_status(&impl_->app.ps2, p);
        if (st != PS2_PORT_OK && st != PS2_PORT_COUNTS_LOST) return false;
    }
    return true;
}

bool FirmwareWorld::run_until_mice_ready(std::uint64_t limit_us) {
    while (!mice_ready() && now_us() < limit_us) run_until_us(now_us() + 10000);
    // one more sample period so that the first (partial) interval after the init has gone by
    run_until_us(now_us() + 2 * FW_SAMPLE_PERIOD_US);
    return mice_ready();
}

std::uint32_t FirmwareWorld::board_pose_lag_samples() const { return (1u << impl_->app.slip_cfg.window_log2) - 1u; }

std::uint64_t FirmwareWorld::first_deadline_us() const { return impl_->first_deadline_us; }
void FirmwareWorld::stall_next_pass(std::uint64_t extra_us) { impl_->stall_us += extra_us; }

bool FirmwareWorld::path_running() const { return impl_->app.path.state == static_cast<std::uint8_t>(FW_PATH_RUNNING); }

WorldStats FirmwareWorld::stats() const {
    WorldStats s = impl_->stats;
    s.late_samples = impl_->app.late_samples;
    s.log_lines_dropped = impl_->app.log.lines_dropped;
    s.uart_overruns = hal_host::uart_overruns();
    s.lcd_violations = impl_->expander.violations().size();
    s.eeprom_violations = impl_->eeprom->violations().size();
    return s;
}

std::string FirmwareWorld::serial_log_with_truth() const {
    std::istringstream in(serial_log());
    std::ostringstream out;
    const double cpi = FW_MOUSE_CPI;
    long long last_seq = -1;
    std::uint64_t sample = 0;
    bool have_header = false, segment_starts = false;
    drsim::Pose2 origin;  // the true pose where the segment's pose starts from (0, 0, 0)
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') {
            out << line << '\n';
            continue;
        }
        if (line.find("left_dx") != std::string::npos) {
            out << line << ",true_x_counts,true_y_counts,true_theta_deg\n";
            segment_starts = have_header;  // a repeated header: the board was reset
            have_header = true;
            continue;
        }
        if (!have_header) continue;
        // seq (first column) unwraps to the firmware's sample number.
        const long long seq = std::stoll(line.substr(0, line.find(',')));
        if (last_seq >= 0) sample += static_cast<std::uint64_t>((seq - last_seq + 65536) % 65536);
        last_seq = seq;
        if (sample >= truth_at_samples_.size()) break;  // a line still in the UART ring at the end
        if (segment_starts) {
            // After a reset the pose starts again from (0, 0, 0), and so does the truth, as a concatenation of
            // simulated traces has it (docs/trace-format.md): it is given in the frame of the robot at the sample
            // before the segment's first row, where a replay of the segment's rows starts.
            origin = sample > 0 ? truth_at_samples_[sample - 1].pose : drsim::Pose2{};
            segment_starts = false;
        }
        const drsim::Pose2 t = relative_pose(origin, truth_at_samples_[sample].pose);
        char buf[128];
        drtool::format_into(buf, ",%.4f,%.4f,%.6f", t.x_in * cpi, t.y_in * cpi, truth_theta_deg(t));
        out << line << buf << '\n';
    }
    return out.str();
}

}  // namespace fwsim
