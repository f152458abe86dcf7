// SPDX-License-Identifier: MIT
#include "fw_sim_pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstring>

#include "errors.hpp"
#include "hal_host.hpp"

extern "C" {
#include "fw_timing.h"
}

namespace drtool {

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// NOLINTNEXTLINE(bugprone-integer-division): FW_UART_BYTE_NS is the firmware's own whole-ns figure, as it uses it
constexpr double kBoardBitNs = static_cast<double>(FW_UART_BYTE_NS) / 10.0;  // 8.7 us: the board's 114943 baud
constexpr double kBoardBaud = static_cast<double>(FW_UART_BAUD);             // 115200, as a reader sets it

// A termios speed as a number of baud (0 for B0 or one not in the table).
double baud_of(speed_t s) {
    static const std::pair<speed_t, double> kRates[] = {
        {B50, 50},         {B75, 75},         {B110, 110},         {B134, 134},         {B150, 150},
        {B200, 200},       {B300, 300},       {B600, 600},         {B1200, 1200},       {B1800, 1800},
        {B2400, 2400},     {B4800, 4800},     {B9600, 9600},       {B19200, 19200},     {B38400, 38400},
        {B57600, 57600},   {B115200, 115200}, {B230400, 230400},   {B460800, 460800},   {B500000, 500000},
        {B576000, 576000}, {B921600, 921600}, {B1000000, 1000000}, {B2000000, 2000000}, {B4000000, 4000000}};
    for (const auto& [b, n] : kRates)
        if (b == s) return n;
    return 0.0;
}

}  // namespace

PtyLink::PtyLink(double speed, std::string link_path)
    : speed_(speed), link_path_(std::move(link_path)), to_reader_(kBoardBitNs, kBoardBaud) {
    int slave = -1;
    char name[256] = {};
    if (::openpty(&master_, &slave, name, nullptr, nullptr) != 0)
        throw InputError(std::string("--pty: cannot open a pseudo-terminal (") + std::strerror(errno) + ")");
    slave_path_ = name;
    ::close(slave);  // the reader opens it; while nobody has it open the master sees POLLHUP
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    ::fcntl(master_, F_SETFD, FD_CLOEXEC);
    if (!link_path_.empty()) {
        ::unlink(link_path_.c_str());  // a link left by a run that was killed
        if (::symlink(slave_path_.c_str(), link_path_.c_str()) != 0) {
            const int e = errno;
            ::close(master_);
            throw InputError("--pty-link " + link_path_ + ": cannot make the link (" + std::strerror(e) + ")");
        }
    }
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;  // no SA_RESTART: a wait in poll() ends at once
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
}

PtyLink::~PtyLink() {
    if (!link_path_.empty()) ::unlink(link_path_.c_str());
    ::close(master_);  // the reader sees the line hang up
}

bool PtyLink::stopped() const { return g_stop != 0; }

void PtyLink::drain() {
    if (!reader_present()) return;
    // The bytes still on the line (the last frames' stop bits come after the world's end) reach the reader too.
    for (const auto& [byte, t] : tx_) to_reader_.send(byte, t);
    tx_.clear();
    std::string out;
    to_reader_.receive_until(~std::uint64_t{0} / 2, out);
    sent_ += out.size();
    for (std::size_t done = 0; done < out.size();) {
        const ssize_t n = ::write(master_, out.data() + done, out.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
        } else if (n < 0 && errno == EAGAIN) {
            ::poll(nullptr, 0, 5);
        } else if (!(n < 0 && errno == EINTR)) {
            lost_full_ += out.size() - done;
            break;
        }
    }
    const int fd = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);  // to see its input queue
    if (fd < 0) return;
    const double until = wall_s() + 2.0;
    // The pty hands written bytes to the slave's queue a moment later (the kernel's flip buffer): the queue must be
    // seen empty a few times over 50 ms before the reader is taken to have read everything.
    int unread = 0, empty_checks = 0;
    while (empty_checks < 5 && wall_s() < until && reader_present()) {
        ::poll(nullptr, 0, 10);
        if (::ioctl(fd, FIONREAD, &unread) != 0) break;
        empty_checks = unread == 0 ? empty_checks + 1 : 0;
    }
    ::close(fd);
}

void PtyLink::listen() {
    hal_host::set_uart_sink([this](std::uint8_t byte, std::uint64_t t_ns) {
        // A byte written while the transmitter was busy (an overrun: a firmware bug the world counts) goes out after
        // the one before, as from the chip's TXREG; frames never overlap on the line.
        if (have_last_ && t_ns < last_frame_ns_ + FW_UART_BYTE_NS) {
            t_ns = last_frame_ns_ + FW_UART_BYTE_NS;
            ++delayed_;
        }
        have_last_ = true;
        last_frame_ns_ = t_ns;
        tx_.emplace_back(byte, t_ns);
    });
}

bool PtyLink::reader_present() const {
    pollfd p{master_, 0, 0};
    return ::poll(&p, 1, 0) >= 0 && (p.revents & POLLHUP) == 0;
}

double PtyLink::reader_baud() const {
    termios t{};
    if (::tcgetattr(master_, &t) != 0) return 0.0;
    return baud_of(cfgetospeed(&t));
}

bool PtyLink::wait_for_reader() {
    while (!stopped() && !reader_present()) ::poll(nullptr, 0, 20);
    if (stopped()) return false;
    ::poll(nullptr, 0, 50);  // the reader sets its line (termios) just after opening it
    return !stopped();
}

void PtyLink::start(const fwsim::FirmwareWorld& w) {
    wall0_s_ = wall_s();
    virt0_us_ = w.now_us();
}

void PtyLink::pump(fwsim::FirmwareWorld& w) {
    const bool present = reader_present();
    const std::uint64_t now_ns = w.now_us() * 1000u;
    if (!present) {
        lost_no_reader_ += tx_.size();  // nobody listens: the bytes are gone, as on a serial line
        tx_.clear();
        to_reader_ = fwsim::UartLineReceiver(kBoardBitNs, kBoardBaud);
        had_reader_ = false;
        return;
    }
    had_reader_ = true;
    double baud = reader_baud();
    if (baud <= 0.0) baud = kBoardBaud;  // B0 or a rate not in the table: taken as set right
    last_baud_ = baud;
    if (baud != kBoardBaud) baud_mismatch_seen_ = true;
    if (baud != to_reader_.rx_baud()) to_reader_.set_rx_baud(baud);
    std::string out;
    for (const auto& [byte, t] : tx_) to_reader_.send(byte, t);
    tx_.clear();
    to_reader_.receive_until(now_ns, out);
    sent_ += out.size();
    std::size_t done = 0;
    while (done < out.size()) {
        const ssize_t n = ::write(master_, out.data() + done, out.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        break;  // EAGAIN: the reader's input buffer is full (it does not read): the rest is lost, as a UART's overrun
    }
    lost_full_ += out.size() - done;
    // The other way: what the reader wrote, at its rate, as the board's receiver at 115200 decodes it.
    char buf[4096];
    for (;;) {
        const ssize_t n = ::read(master_, buf, sizeof buf);
        if (n <= 0) break;  // EAGAIN, or EIO when the reader has just closed it
        std::string in(buf, static_cast<std::size_t>(n));
        if (baud != kBoardBaud) {
            fwsim::UartLineReceiver line(1e9 / baud, kBoardBaud);
            const double frame_ns = 10.0 * 1e9 / baud;
            for (std::size_t i = 0; i < in.size(); ++i)
                line.send(static_cast<std::uint8_t>(in[i]),
                          static_cast<std::uint64_t>(std::ceil(static_cast<double>(i) * frame_ns)));
            std::string decoded;
            line.receive_until(static_cast<std::uint64_t>(static_cast<double>(in.size() + 1) * frame_ns), decoded);
            in = std::move(decoded);
        }
        received_ += in.size();
        w.send_to_board(in);
    }
}

void PtyLink::run_until_us(fwsim::FirmwareWorld& w, std::uint64_t t_us) {
    for (;;) {
        pump(w);
        if (w.now_us() >= t_us || stopped() || w.power_lost()) return;
        // The virtual time the wall clock has reached; the world runs to it in slices of at most 2 ms of it, so the
        // bytes go out within a few milliseconds of their time.
        const double due_us = static_cast<double>(virt0_us_) + (wall_s() - wall0_s_) * speed_ * 1e6;
        const auto due = static_cast<std::uint64_t>(due_us);
        if (due > w.now_us()) {
            w.run_until_us(std::min({t_us, due, w.now_us() + 2000}));
            continue;
        }
        pollfd p{master_, POLLIN, 0};
        ::poll(&p, 1, 1);  // ahead of the wall clock: wait a millisecond, or for bytes from the reader
    }
}

std::string PtyLink::summary() const {
    std::string s = "pty " + slave_path_ + ": " + std::to_string(sent_) + " bytes to the reader";
    if (lost_no_reader_ > 0)
        s += ", " + std::to_string(lost_no_reader_) + " sent while no reader had the port open (lost)";
    if (lost_full_ > 0) s += ", " + std::to_string(lost_full_) + " lost because the reader did not read them";
    s += ", " + std::to_string(received_) +
         " bytes from the reader to the board's RX pin (serial commands: docs/serial-protocol.md)";
    if (delayed_ > 0)
        s += ", " + std::to_string(delayed_) + " written while the transmitter was busy (sent after the one before)";
    if (baud_mismatch_seen_)
        s += "; the reader's port was not at " + std::to_string(static_cast<long>(kBoardBaud)) +
             " baud, so it got what a receiver at its rate decodes (last " +
             std::to_string(static_cast<long>(last_baud_)) + ")";
    return s;
}

}  // namespace drtool
