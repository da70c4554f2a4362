#pragma once
// Private to omni::avr: the facts of the Arduino Mega 2560 the board join needs, in the ATmega2560's
// data space (datasheet 2549Q, "Register Summary") and the Arduino core's pin numbering (its
// variants/mega/pins_arduino.h): which port bit a pin is, which timer compare output drives a PWM
// pin, which external interrupt an interrupt pin raises.

#include <array>
#include <cstdint>
#include <optional>

namespace omni::avr::mega2560 {

inline constexpr std::uint32_t kClockHz = 16'000'000;
inline constexpr int kPins = 70;
inline constexpr std::uint16_t kRamEnd = 0x21FF;  ///< the last byte of the 8 KiB of SRAM
inline constexpr std::uint16_t kSpl = 0x5D;       ///< stack pointer, low and high byte
inline constexpr std::uint16_t kSph = 0x5E;

/// Port and bit of an Arduino pin number.
struct PortBit {
  char port;
  std::uint8_t bit;
};
inline constexpr std::array<PortBit, kPins> kPinPort{{
    {'E', 0}, {'E', 1}, {'E', 4}, {'E', 5}, {'G', 5}, {'E', 3}, {'H', 3}, {'H', 4}, {'H', 5},
    {'H', 6}, {'B', 4}, {'B', 5}, {'B', 6}, {'B', 7}, {'J', 1}, {'J', 0}, {'H', 1}, {'H', 0},
    {'D', 3}, {'D', 2}, {'D', 1}, {'D', 0}, {'A', 0}, {'A', 1}, {'A', 2}, {'A', 3}, {'A', 4},
    {'A', 5}, {'A', 6}, {'A', 7}, {'C', 7}, {'C', 6}, {'C', 5}, {'C', 4}, {'C', 3}, {'C', 2},
    {'C', 1}, {'C', 0}, {'D', 7}, {'G', 2}, {'G', 1}, {'G', 0}, {'L', 7}, {'L', 6}, {'L', 5},
    {'L', 4}, {'L', 3}, {'L', 2}, {'L', 1}, {'L', 0}, {'B', 3}, {'B', 2}, {'B', 1}, {'B', 0},
    {'F', 0}, {'F', 1}, {'F', 2}, {'F', 3}, {'F', 4}, {'F', 5}, {'F', 6}, {'F', 7}, {'K', 0},
    {'K', 1}, {'K', 2}, {'K', 3}, {'K', 4}, {'K', 5}, {'K', 6}, {'K', 7}}};

/// The data-space address of a port's PORTx register (PINx is two below, DDRx one below).
[[nodiscard]] constexpr std::optional<std::uint16_t> port_register(char port) {
  switch (port) {
    case 'A': return 0x22;
    case 'B': return 0x25;
    case 'C': return 0x28;
    case 'D': return 0x2B;
    case 'E': return 0x2E;
    case 'F': return 0x31;
    case 'G': return 0x34;
    case 'H': return 0x102;
    case 'J': return 0x105;
    case 'K': return 0x108;
    case 'L': return 0x10B;
    default: return std::nullopt;
  }
}

/// A timer's compare output (OCnX) and the registers that define its waveform.
struct CompareOutput {
  int timer;              ///< 0..5
  int channel;            ///< 0 = A, 1 = B, 2 = C
  bool sixteen_bit;       ///< timers 1, 3, 4, 5
  std::uint16_t tccr_a;   ///< COMnX bits and WGMn1:0
  std::uint16_t tccr_b;   ///< WGMn2 (8-bit) or WGMn3:2 (16-bit)
  std::uint16_t ocr;      ///< OCRnX (low byte first for 16-bit)
  std::uint16_t icr;      ///< ICRn (16-bit timers), 0 otherwise
};

/// The compare output on an Arduino PWM pin (2-13, 44-46), none on any other pin.
[[nodiscard]] constexpr std::optional<CompareOutput> compare_output(int pin) {
  switch (pin) {
    case 2: return CompareOutput{3, 1, true, 0x90, 0x91, 0x9A, 0x96};
    case 3: return CompareOutput{3, 2, true, 0x90, 0x91, 0x9C, 0x96};
    case 4: return CompareOutput{0, 1, false, 0x44, 0x45, 0x48, 0};
    case 5: return CompareOutput{3, 0, true, 0x90, 0x91, 0x98, 0x96};
    case 6: return CompareOutput{4, 0, true, 0xA0, 0xA1, 0xA8, 0xA6};
    case 7: return CompareOutput{4, 1, true, 0xA0, 0xA1, 0xAA, 0xA6};
    case 8: return CompareOutput{4, 2, true, 0xA0, 0xA1, 0xAC, 0xA6};
    case 9: return CompareOutput{2, 1, false, 0xB0, 0xB1, 0xB4, 0};
    case 10: return CompareOutput{2, 0, false, 0xB0, 0xB1, 0xB3, 0};
    case 11: return CompareOutput{1, 0, true, 0x80, 0x81, 0x88, 0x86};
    case 12: return CompareOutput{1, 1, true, 0x80, 0x81, 0x8A, 0x86};
    case 13: return CompareOutput{0, 0, false, 0x44, 0x45, 0x47, 0};
    case 44: return CompareOutput{5, 2, true, 0x120, 0x121, 0x12C, 0x126};
    case 45: return CompareOutput{5, 1, true, 0x120, 0x121, 0x12A, 0x126};
    case 46: return CompareOutput{5, 0, true, 0x120, 0x121, 0x128, 0x126};
    default: return std::nullopt;
  }
}

/// The external interrupt (INTn) an interrupt pin raises; its vector is n + 1.
[[nodiscard]] constexpr std::optional<int> external_interrupt(int pin) {
  switch (pin) {
    case 2: return 4;
    case 3: return 5;
    case 18: return 3;
    case 19: return 2;
    case 20: return 1;
    case 21: return 0;
    default: return std::nullopt;
  }
}

/// The ADC channel of an analog pin A0-A15 (Arduino pins 54-69).
[[nodiscard]] constexpr std::optional<int> adc_channel(int pin) {
  if (pin >= 54 && pin < 70) {
    return pin - 54;
  }
  return std::nullopt;
}

}  // namespace omni::avr::mega2560
