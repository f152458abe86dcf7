// SPDX-License-Identifier: MIT
// ps2_host_model.hpp: a scripted PS/2 host (a PC's mouse port, not our firmware) for one emulated mouse, to
// make captures with the timings that real hosts use. It sends bytes with request-to-send and reads the
// mouse's bytes, both with the firmware's frame codecs (ps2_tx, ps2_rx), in the emulator's virtual time.
//
// Request-to-send (Chapweske, "The PS/2 Mouse/Keyboard Protocol", host-to-device: Clock low >= 100 µs, Data
// low, Clock released). How long Clock is held and when Data falls are the host's choice:
//   inhibit_us         Clock low until its release, 100..500 µs (a QNX host holds ~490-500 µs)
//   DataFall::kWithRelease       Data falls at the instant Clock is released: one sample at any rate
//   DataFall::kOneSampleBefore   Data falls in the recorder's sample just before the release's
//   DataFall::kLeadUs            Data falls data_lead_us before the release (a QNX host: 172 µs)
#pragma once

#include <cstdint>
#include <vector>

#include "ps2_emulator.hpp"
#include "ps2_frame.h"
#include "ps2_recorder.hpp"

namespace ps2sim {

struct HostTiming {
    enum class DataFall { kWithRelease, kOneSampleBefore, kLeadUs };
    std::uint64_t inhibit_us = 200;
    DataFall data_fall = DataFall::kLeadUs;
    std::uint64_t data_lead_us = 20;  // kLeadUs only; < inhibit_us
};

struct HostByte {
    std::uint64_t t_us;  // its stop bit's falling edge
    std::uint8_t byte;
};

class Ps2ScriptedHost {
  public:
    // recorder: the analyzer whose samples kOneSampleBefore refers to (needed for it; optional otherwise).
    // Registers the port's ISR; construct after the emulator. Throws std::invalid_argument on a timing
    // outside 100..500 µs, a lead not below the hold, or kOneSampleBefore without a recorder.
    Ps2ScriptedHost(std::uint8_t port, Ps2MouseEmulator& mouse, HostTiming timing, Ps2BusRecorder* recorder = nullptr);
    ~Ps2ScriptedHost();
    Ps2ScriptedHost(const Ps2ScriptedHost&) = delete;
    Ps2ScriptedHost& operator=(const Ps2ScriptedHost&) = delete;

    std::uint64_t now_us() const { return t_us_; }
    // Runs the mouse to t_us (no earlier than now).
    void run_until(std::uint64_t t_us);
    void run_for(std::uint64_t dt_us) { run_until(t_us_ + dt_us); }
    // Sends one byte (request-to-send, then the device clocks it in). Returns the transmitter's result.
    ps2_tx_result_t send(std::uint8_t byte);
    // Sends a command byte, then waits until `replies` more bytes have come (or reply_limit_us passed).
    ps2_tx_result_t command(std::uint8_t byte, std::size_t replies, std::uint64_t reply_limit_us = 25000);
    // Bytes received from the mouse (valid frames), in order.
    const std::vector<HostByte>& received() const { return got_; }
    unsigned frame_errors() const { return frame_errors_; }  // device frames ps2_rx rejected

  private:
    static void isr(void* ctx, std::uint8_t port);
    void on_edge();
    void request_to_send();

    std::uint8_t port_;
    Ps2MouseEmulator& mouse_;
    HostTiming timing_;
    Ps2BusRecorder* rec_;
    std::uint64_t t_us_ = 0;
    ps2_rx_t rx_{};
    ps2_tx_t tx_{};
    bool sending_ = false;
    ps2_tx_result_t tx_result_ = PS2_TX_BUSY;
    std::vector<HostByte> got_;
    unsigned frame_errors_ = 0;
};

}  // namespace ps2sim
