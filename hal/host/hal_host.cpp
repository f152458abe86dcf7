// SPDX-License-Identifier: MIT
// hal_host.cpp: the host implementation of hal/include/hal_*.h for the simulation.
#include "hal_host.hpp"

#include <stdexcept>
#include <utility>

extern "C" {
#include "fw_timing.h"
#include "hal_board.h"
#include "hal_buttons.h"
#include "hal_leds.h"
#include "hal_pwm.h"
#include "hal_spi.h"
#include "hal_time.h"
#include "hal_uart.h"
}

namespace hal_host
{
namespace
{

struct State {
    std::uint64_t now_ns = 0;
    std::uint64_t time_origin_ns = 0; // virtual time of hal_time_init()
    SpiSink spi_sink;
    SpiDevice spi_eeprom;
    std::uint8_t spi_miso_idle = 0xFF;
    std::uint32_t spi_byte_ns = 0;
    std::uint64_t spi_transactions = 0;
    bool spi_init = false;
    std::uint32_t uart_byte_ns = FW_UART_BYTE_NS;
    std::uint64_t uart_free_at_ns = 0;
    std::string uart;
    std::uint64_t uart_overruns = 0;
    bool uart_tx_irq = false;               // hal_uart_tx_irq_enable()d
    std::uint64_t uart_tx_irq_since_ns = 0; // when it was last turned on
    std::function<void()> uart_tx_isr;      // the application's hook, called by run_uart_tx_isr()
    UartSink uart_sink;                     // every byte sent, with its time
    std::string uart_rx;                    // every byte arrived on RX1
    bool uart_rx_on = false;                // hal_uart_rx_enable()d
    std::uint8_t rx_ring[HAL_UART_RX_RING_BYTES] = {};
    std::uint8_t rx_head = 0, rx_tail = 0; // as the PIC18's (hal_pic18_internal.h)
    bool rx_lost = false;
    std::uint8_t rx_lost_at = 0;
    std::uint16_t pwm[HAL_PWM_CHANNELS] = {0, 0};
    std::vector<PwmChange> pwm_history;
    std::uint8_t buttons = 0;
    std::uint8_t leds = 0;
    bool board_init = false;
    std::uint64_t wdt_kicks = 0;
    bool wdt_enabled = false;
    std::function<void(const char *)> hook;
};

State &st()
{
    static State s;
    return s;
}

void hook(const char *name)
{
    if (st().hook)
        st().hook(name);
}

void emit(SpiEvent::Kind k, std::uint8_t b = 0)
{
    if (st().spi_sink)
        st().spi_sink(SpiEvent{k, b, st().now_ns});
}

} // namespace

void reset()
{
    SpiSink keep_sink = std::move(st().spi_sink);
    SpiDevice keep_eeprom = std::move(st().spi_eeprom);
    auto keep_hook = std::move(st().hook);
    auto keep_tx_isr = std::move(st().uart_tx_isr);
    UartSink keep_uart_sink = std::move(st().uart_sink);
    st() = State{};
    st().spi_sink = std::move(keep_sink);
    st().spi_eeprom = std::move(keep_eeprom);
    st().hook = std::move(keep_hook);
    st().uart_tx_isr = std::move(keep_tx_isr);
    st().uart_sink = std::move(keep_uart_sink);
}
std::uint64_t now_ns()
{
    return st().now_ns;
}
void set_time_ns(std::uint64_t t_ns)
{
    if (t_ns < st().now_ns)
        throw std::logic_error("hal_host::set_time_ns: virtual time must not go backwards");
    st().now_ns = t_ns;
}
void advance_ns(std::uint64_t dt_ns)
{
    st().now_ns += dt_ns;
}

void set_spi_sink(SpiSink sink)
{
    st().spi_sink = std::move(sink);
}
void set_spi_eeprom(SpiDevice device)
{
    st().spi_eeprom = std::move(device);
}
void set_spi_miso_idle(std::uint8_t byte)
{
    st().spi_miso_idle = byte;
}
void set_spi_byte_ns(std::uint32_t ns)
{
    st().spi_byte_ns = ns;
}
std::uint64_t spi_transactions()
{
    return st().spi_transactions;
}
bool spi_initialised()
{
    return st().spi_init;
}

void set_uart_byte_ns(std::uint32_t ns)
{
    st().uart_byte_ns = ns;
}
void set_uart_tx_isr(std::function<void()> isr)
{
    st().uart_tx_isr = std::move(isr);
}
bool uart_tx_irq_enabled()
{
    return st().uart_tx_irq;
}
std::uint64_t uart_tx_isr_due_ns()
{
    return st().uart_tx_irq ? std::max(st().uart_free_at_ns, st().uart_tx_irq_since_ns) : UINT64_MAX;
}
void run_uart_tx_isr(std::uint64_t until_ns)
{
    // Each call at the moment the transmit register became free (or the interrupt was turned on), as the vector
    // would have made it, even if that moment is behind the present: the bytes a long main-loop pass queued go out
    // during the pass, as on the chip. The present is put back afterwards.
    State &s = st();
    const std::uint64_t present = s.now_ns;
    while (s.uart_tx_irq && s.uart_tx_isr) {
        const std::uint64_t due = uart_tx_isr_due_ns();
        if (due > until_ns)
            break;
        s.now_ns = std::max(due, s.time_origin_ns);
        s.uart_tx_isr();
    }
    s.now_ns = present;
}
const std::string &uart_output()
{
    return st().uart;
}
void set_uart_sink(UartSink sink)
{
    st().uart_sink = std::move(sink);
}
namespace
{
void rx_mark_lost()
{
    State &s = st();
    if (!s.rx_lost)
        s.rx_lost_at = s.rx_head;
    s.rx_lost = true;
}
void rx_store(std::uint8_t byte)
{
    State &s = st();
    if (!s.uart_rx_on)
        return; // CREN = 0: the receiver ignores the line
    if (static_cast<std::uint8_t>(s.rx_head - s.rx_tail) < HAL_UART_RX_RING_BYTES) {
        s.rx_ring[s.rx_head & (HAL_UART_RX_RING_BYTES - 1u)] = byte;
        ++s.rx_head;
    } else {
        rx_mark_lost();
    }
}
} // namespace

void uart_rx_arrived(std::uint8_t byte)
{
    st().uart_rx.push_back(static_cast<char>(byte));
    rx_store(byte);
}
void uart_rx_framing_error()
{
    rx_store(HAL_UART_RX_GARBLED);
}
void uart_rx_overrun()
{
    if (st().uart_rx_on)
        rx_mark_lost();
}
const std::string &uart_rx_input()
{
    return st().uart_rx;
}
std::string take_uart_output()
{
    return std::exchange(st().uart, std::string());
}
std::uint64_t uart_overruns()
{
    return st().uart_overruns;
}

std::uint16_t pwm_duty_permille(int channel)
{
    if (channel < 0 || channel >= HAL_PWM_CHANNELS)
        throw std::out_of_range("hal_host::pwm_duty_permille: channel");
    return st().pwm[channel];
}
const std::vector<PwmChange> &pwm_history()
{
    return st().pwm_history;
}

void set_buttons(std::uint8_t pressed_mask)
{
    st().buttons = pressed_mask;
}
std::uint8_t leds()
{
    return st().leds;
}
bool board_initialised()
{
    return st().board_init;
}
std::uint64_t watchdog_kicks()
{
    return st().wdt_kicks;
}
bool watchdog_enabled()
{
    return st().wdt_enabled;
}
void set_call_hook(std::function<void(const char *)> h)
{
    st().hook = std::move(h);
}

} // namespace hal_host

using hal_host::st;

extern "C" {

void hal_time_init(void)
{
    hal_host::hook("hal_time_init");
    st().time_origin_ns = st().now_ns;
}
uint32_t hal_time_us(void)
{
    hal_host::hook("hal_time_us");
    return static_cast<uint32_t>((st().now_ns - st().time_origin_ns) / 1000u);
}
uint16_t hal_time_ticks(void)
{
    hal_host::hook("hal_time_ticks");
    return static_cast<uint16_t>((st().now_ns - st().time_origin_ns) / (FW_TICK_PERIOD_US * 1000u));
}

void hal_spi_init(void)
{
    hal_host::hook("hal_spi_init");
    st().spi_init = true;
}
// One transaction to the LCD's expander: /CS low, the bytes, /CS high (its SO is not wired: hardware.md §1).
static void spi_expander_transaction(const uint8_t *bytes, uint8_t count)
{
    using K = hal_host::SpiEvent::Kind;
    hal_host::emit(K::kSelect);
    for (uint8_t i = 0; i < count; ++i) {
        st().now_ns += st().spi_byte_ns; // the byte has been clocked out when the expander sees it
        hal_host::emit(K::kByte, bytes[i]);
    }
    hal_host::emit(K::kDeselect);
    ++st().spi_transactions;
}
void hal_spi_write(const uint8_t *bytes, uint8_t count)
{
    hal_host::hook("hal_spi_write");
    spi_expander_transaction(bytes, count);
}
void hal_spi_transfer(uint8_t device, uint8_t *buf, uint8_t count)
{
    hal_host::hook("hal_spi_transfer");
    using K = hal_host::SpiEvent::Kind;
    if (device != HAL_SPI_EEPROM) {
        spi_expander_transaction(buf, count);
        for (uint8_t i = 0; i < count; ++i)
            buf[i] = st().spi_miso_idle; // what reads back from the unwired SO
        return;
    }
    auto &dev = st().spi_eeprom;
    auto event = [&](K k, std::uint8_t b) -> std::uint8_t {
        return dev ? dev(hal_host::SpiEvent{k, b, st().now_ns}) : st().spi_miso_idle;
    };
    (void)event(K::kSelect, 0);
    for (uint8_t i = 0; i < count; ++i) {
        st().now_ns += st().spi_byte_ns; // the byte has been clocked through when the device has seen it
        buf[i] = event(K::kByte, buf[i]);
    }
    (void)event(K::kDeselect, 0);
    ++st().spi_transactions;
}
void hal_spi_expander_reset(uint8_t asserted)
{
    hal_host::hook("hal_spi_expander_reset");
    using K = hal_host::SpiEvent::Kind;
    hal_host::emit(asserted ? K::kResetAssert : K::kResetRelease);
}

void hal_uart_init(void)
{
    hal_host::hook("hal_uart_init");
}
uint8_t hal_uart_tx_ready(void)
{
    hal_host::hook("hal_uart_tx_ready");
    return st().now_ns >= st().uart_free_at_ns ? 1u : 0u;
}
void hal_uart_write(uint8_t byte)
{
    hal_host::hook("hal_uart_write");
    if (st().now_ns < st().uart_free_at_ns)
        ++st().uart_overruns;
    st().uart.push_back(static_cast<char>(byte));
    st().uart_free_at_ns = st().now_ns + st().uart_byte_ns;
    if (st().uart_sink)
        st().uart_sink(byte, st().now_ns);
}
void hal_uart_rx_enable(void)
{
    hal_host::hook("hal_uart_rx_enable");
    st().uart_rx_on = true;
}
hal_uart_rx_status_t hal_uart_rx_read(uint8_t *byte)
{
    hal_host::hook("hal_uart_rx_read");
    auto &s = st();
    if (s.rx_lost && s.rx_lost_at == s.rx_tail) {
        s.rx_lost = false;
        return HAL_UART_RX_LOST;
    }
    if (s.rx_head == s.rx_tail)
        return HAL_UART_RX_NONE;
    *byte = s.rx_ring[s.rx_tail & (HAL_UART_RX_RING_BYTES - 1u)];
    ++s.rx_tail;
    return HAL_UART_RX_BYTE;
}
void hal_uart_tx_irq_enable(void)
{
    if (!st().uart_tx_irq)
        st().uart_tx_irq_since_ns = st().now_ns;
    st().uart_tx_irq = true;
}
uint8_t hal_uart_tx_irq_disable(void)
{
    const bool was = st().uart_tx_irq;
    st().uart_tx_irq = false;
    return was ? 1u : 0u;
}
void hal_uart_tx_irq_restore(uint8_t was_enabled)
{
    if (was_enabled != 0u)
        st().uart_tx_irq = true; // (its "since" unchanged: it was on before the section)
}

void hal_pwm_init(void)
{
    hal_host::hook("hal_pwm_init");
    for (int ch = 0; ch < HAL_PWM_CHANNELS; ++ch)
        st().pwm[ch] = 0;
}
void hal_pwm_set_duty_permille(hal_pwm_channel_t channel, uint16_t duty_permille)
{
    hal_host::hook("hal_pwm_set_duty_permille");
    if (channel < 0 || channel >= HAL_PWM_CHANNELS)
        return;
    if (duty_permille > FW_PWM_DUTY_MAX_PERMILLE)
        duty_permille = FW_PWM_DUTY_MAX_PERMILLE;
    if (st().pwm[channel] != duty_permille) {
        st().pwm[channel] = duty_permille;
        st().pwm_history.push_back({st().now_ns, static_cast<int>(channel), duty_permille});
    }
}

void hal_buttons_init(void)
{
    hal_host::hook("hal_buttons_init");
}
uint8_t hal_buttons_read(void)
{
    hal_host::hook("hal_buttons_read");
    return st().buttons;
}

void hal_leds_init(void)
{
    hal_host::hook("hal_leds_init");
    st().leds = 0;
}
void hal_leds_write(uint8_t mask)
{
    hal_host::hook("hal_leds_write");
    st().leds = mask;
}
uint8_t hal_leds_read(void)
{
    hal_host::hook("hal_leds_read");
    return st().leds;
}

void hal_board_init(void)
{
    hal_host::hook("hal_board_init");
    hal_leds_init();
    hal_buttons_init();
    hal_time_init();
    hal_pwm_init();
    hal_spi_init();
    hal_uart_init();
    st().board_init = true;
}
void hal_board_watchdog_kick(void)
{
    hal_host::hook("hal_board_watchdog_kick");
    ++st().wdt_kicks;
}
void hal_board_watchdog_enable(void)
{
    hal_host::hook("hal_board_watchdog_enable");
    st().wdt_enabled = true;
}

} // extern "C"
