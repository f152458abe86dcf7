// SPDX-License-Identifier: MIT
// hal_host.hpp: control side of the host HAL (the simulation's view of the board).
//
// The firmware sees only hal/include/hal_*.h. The simulation drives this: virtual time (it
// only moves when set or advanced here, or by an optional per-byte cost of SPI/UART), the SPI
// bus as a stream of events for the LCD model, the UART as a captured byte string with a
// modelled "tx ready", PWM duties with their history, the buttons, the LEDs.
// Not thread-safe: one simulated board per process at a time (the firmware's HAL is global).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hal_host
{

// ---- Time ----
void reset(); // power-on state of everything below, time = 0 (keeps the SPI sink, call hook, UART hook)
std::uint64_t now_ns();
void set_time_ns(std::uint64_t t_ns); // must not go backwards (throws std::logic_error)
void advance_ns(std::uint64_t dt_ns);
inline void advance_us(std::uint64_t dt_us)
{
    advance_ns(dt_us * 1000u);
}

// ---- SPI ----
struct SpiEvent {
    enum class Kind { kSelect, kByte, kDeselect, kResetAssert, kResetRelease };
    Kind kind;
    std::uint8_t byte;  // for kByte
    std::uint64_t t_ns; // virtual time of the event
};
using SpiSink = std::function<void(const SpiEvent &)>;
void set_spi_sink(SpiSink sink); // receives every event of the expander (/CS RA2; none kept otherwise)
// The EEPROM's side of the bus (/CS RA3, hal_spi_transfer(HAL_SPI_EEPROM, ...)): every event of its transactions;
// for a kByte, the device returns the byte it drove on SO meanwhile (full duplex). Without a device, SDI1 reads
// set_spi_miso_idle()'s byte (default 0xFF). reset() keeps the device.
using SpiDevice = std::function<std::uint8_t(const SpiEvent &)>;
void set_spi_eeprom(SpiDevice device);
void set_spi_miso_idle(std::uint8_t byte); // what SDI1 reads with no device answering (a MISO stuck high or low)
// Virtual time each SPI byte takes (default 0: the bus is instantaneous). Set FW_SPI_BYTE_NS to
// model the real 2.5 MHz bus; time then advances inside hal_spi_write().
void set_spi_byte_ns(std::uint32_t ns);
std::uint64_t spi_transactions(); // completed hal_spi_write() calls since reset()
bool spi_initialised();

// ---- UART ----
// Virtual time one byte occupies the transmitter (default FW_UART_BYTE_NS = 87 us at 115200).
// 0 = always ready. hal_uart_tx_ready() is 1 once the previous byte has left.
void set_uart_byte_ns(std::uint32_t ns);
const std::string &uart_output(); // every byte written since reset()
std::string take_uart_output();   // returns and clears it
std::uint64_t uart_overruns();    // hal_uart_write() while not ready (a firmware bug)
// The transmit interrupt (hal_uart.h): the application's hook, and its calls up to a time. The simulation calls
// run_uart_tx_isr(t) as time passes; each call happens at the virtual time the interrupt would have come (the
// transmitter free, or the interrupt turned on), even inside a main-loop pass the simulation has charged already.
void set_uart_tx_isr(std::function<void()> isr);
bool uart_tx_irq_enabled();
std::uint64_t uart_tx_isr_due_ns(); // UINT64_MAX while the interrupt is off
void run_uart_tx_isr(std::uint64_t until_ns);
// The transmit line (TX1): each byte hal_uart_write() sends, with the virtual time its start bit goes out (drtool
// fw-sim --pty paces a pseudo-terminal by it). Empty by default; reset() keeps it.
using UartSink = std::function<void(std::uint8_t byte, std::uint64_t t_ns)>;
void set_uart_sink(UartSink sink);
// The receive line (RX1): the simulation calls this when a byte has arrived at the board's pin (its stop bit). Every
// byte is kept in order (uart_rx_input); once the firmware has called hal_uart_rx_enable(), it also goes into the
// receive ring as the PIC18's vector puts it there (hal_pic18_isr.c: 128 bytes, a full ring loses the byte and
// marks the loss), for hal_uart_rx_read().
void uart_rx_arrived(std::uint8_t byte);
// A byte that arrived with a framing error (FERR): the ring gets HAL_UART_RX_GARBLED.
void uart_rx_framing_error();
// The receiver overran (OERR: the vector held off past the EUSART's two-byte FIFO): a loss marked here.
void uart_rx_overrun();
const std::string &uart_rx_input(); // every byte arrived since reset()

// ---- PWM ----
struct PwmChange {
    std::uint64_t t_ns;
    int channel;
    std::uint16_t duty_permille;
};
std::uint16_t pwm_duty_permille(int channel);
const std::vector<PwmChange> &pwm_history(); // every call that changed a duty

// ---- Buttons, LEDs, board ----
void set_buttons(std::uint8_t pressed_mask); // HAL_BUTTON_* bits
std::uint8_t leds();
bool board_initialised();
std::uint64_t watchdog_kicks();
bool watchdog_enabled();

// ---- Observing the firmware ----
// Called at the entry of every HAL function with its name (e.g. to measure virtual time spent
// between HAL calls, or to count calls). Empty by default.
void set_call_hook(std::function<void(const char *name)> hook);

} // namespace hal_host
