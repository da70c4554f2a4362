#pragma once
// An Arduino Mega 2560 emulated by simavr (its ATmega2560 core at 16 MHz) running a sketch's own
// ELF: the very binary a user flashes. The board is driven cycle by cycle from outside: pin levels
// scheduled at the cycle they change, bytes into UART0 at the baud rate, a voltage on an analog
// pin; read back are the bridge inputs' duty (from the timers' compare registers and the port bits,
// as the pins show them), the bytes out of UART0 and what the emulated CPU did (cycles per loop,
// interrupt latency, stack depth). simavr stays behind this header.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace omni::avr {

/// The wiring the sketch's pins.hpp describes (firmware/arduino/omni_firmware/pins.hpp): Arduino pin
/// numbers. tests/avr checks that the defaults are that file's.
struct Wiring {
  std::array<int, 3> encoder_a{2, 3, 18};  ///< one Hall channel a motor, on interrupt pins
  std::array<int, 3> in1{4, 6, 8};         ///< H-bridge inputs on PWM pins: forward
  std::array<int, 3> in2{5, 7, 9};         ///< backward
  std::array<int, 3> enable{22, 24, 26};   ///< bridge enable, held high
  int battery = 54;                        ///< A0
  double battery_divider = 3.0;            ///< (R1 + R2) / R2
  long baud = 115200;
};

/// What the emulated CPU did, since the board started.
struct BoardStats {
  std::uint64_t cycles = 0;
  std::uint64_t loop_iterations = 0;
  /// Cycles of the longest loop() pass that wrote to the serial port (a firmware tick: poll, the
  /// tick, the frame's encoding, up to its first byte handed to HardwareSerial::write), and their sum
  /// and count, interrupts taken meanwhile included.
  std::uint64_t tick_cycles_max = 0;
  std::uint64_t tick_cycles_sum = 0;
  std::uint64_t ticks = 0;
  /// Cycles from an encoder edge to its interrupt handler's first instruction.
  std::uint64_t edge_latency_max = 0;
  std::uint64_t edge_latency_sum = 0;
  std::uint64_t edges = 0;
  std::uint64_t edges_missed = 0;  ///< edges whose handler had not run when the next came
  /// The stack's deepest point: bytes below the top of RAM, and the static RAM under it.
  int stack_bytes_max = 0;
  int static_ram_bytes = 0;
  std::uint64_t uart_bytes_out = 0;  ///< bytes the sketch wrote to UART0
};

class AvrBoard {
 public:
  /// Loads elf_path into a fresh ATmega2560 (reset state, 16 MHz, 5 V supply and reference).
  /// @throws std::invalid_argument naming the file when it cannot be read as an AVR ELF, lacks the
  /// symbols the join needs (loop, HardwareSerial::write, the encoder pins' vectors), or when a
  /// wiring pin cannot do its job (a bridge input on a pin without PWM, an encoder without an
  /// interrupt, a battery pin that is not analog).
  AvrBoard(const std::string& elf_path, Wiring wiring = {});
  ~AvrBoard();
  AvrBoard(const AvrBoard&) = delete;
  AvrBoard& operator=(const AvrBoard&) = delete;

  /// The emulated clock now, cycles since reset.
  [[nodiscard]] std::uint64_t cycle() const noexcept;
  /// Runs the CPU until cycle() >= until, applying the scheduled pin changes at their cycle and
  /// integrating the bridge inputs' duty. False when the firmware crashed (simavr stopped it).
  bool run_until(std::uint64_t until);

  /// Encoder wheel's Hall level now, before the sketch runs (no edge counted).
  void set_encoder_level(int wheel, bool high);
  /// Encoder wheel's Hall level becomes high at cycle at (>= cycle(); in order per wheel).
  void schedule_encoder(int wheel, bool high, std::uint64_t at);
  /// The voltage on the battery pin from now on, before the divider.
  void set_battery_v(double battery_v);
  /// Queues bytes for UART0's receiver: they arrive one by one at the baud rate.
  void uart_send(const std::uint8_t* data, std::size_t n);
  /// Bytes UART0 sent since the last call, in order.
  void take_uart_output(std::vector<std::uint8_t>& bytes);

  /// The signed duty each motor saw since the last call, averaged over time: in1's duty minus
  /// in2's, each from its timer's compare register and waveform while the PWM drives the pin, or the
  /// pin's port bit while it does not. Bridges whose enable pin was low count as open (nan).
  [[nodiscard]] std::array<double, 3> take_duty();

  /// The address of an ELF symbol (RAM symbols in the data space, 0x800000 removed); 0 if none.
  [[nodiscard]] std::uint32_t symbol(const std::string& name) const;
  /// n bytes of the data space (registers and RAM) from address, as the CPU sees them now.
  [[nodiscard]] std::vector<std::uint8_t> read_data(std::uint32_t address, std::size_t n) const;

  [[nodiscard]] const BoardStats& stats() const noexcept;
  [[nodiscard]] const Wiring& wiring() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omni::avr
