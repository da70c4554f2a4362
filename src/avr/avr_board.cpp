#include "omni/avr/avr_board.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <deque>
#include <limits>
#include <stdexcept>

#include <simavr/avr_adc.h>
#include <simavr/avr_extint.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>

#include "mega2560.hpp"

namespace omni::avr {
namespace {

namespace m = mega2560;

// Cycles between two looks at the bridge inputs: 64 a millisecond, so that a PWM written mid-step
// counts from within 16 us of when it was written.
constexpr std::uint64_t kDutySampleCycles = 250;
constexpr std::uint32_t kDataSpace = 0x800000;
const std::uint32_t kUart0 = static_cast<std::uint32_t>(AVR_IOCTL_UART_GETIRQ('0'));  // where avr-gcc's ELF puts RAM addresses

// simavr logs through one global function; what it says while a board runs goes to that board.
thread_local std::string* t_log = nullptr;

void board_logger(avr_t* /*avr*/, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) {
    return;  // simavr's warnings about registers it does not model are not the sketch's
  }
  char text[512];
  std::vsnprintf(text, sizeof text, format, ap);
  if (t_log != nullptr && t_log->size() < 4096) {
    *t_log += text;
  }
}

std::string pin_text(int pin) { return "pin " + std::to_string(pin); }

// What is wrong with the file as an AVR ELF, before simavr reads it (it crashes on an x86 ELF and
// prints the C library's errno for a file that is not an ELF at all); empty when it is one.
std::string not_an_avr_elf(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return std::string("cannot be opened: ") + std::strerror(errno);
  }
  unsigned char header[20] = {};
  const std::size_t got = std::fread(header, 1, sizeof header, f);
  std::fclose(f);
  if (got < sizeof header || header[0] != 0x7f || header[1] != 'E' || header[2] != 'L' || header[3] != 'F') {
    return "is not an ELF file (the sketch built for the Mega 2560 is one: omni_firmware.elf)";
  }
  constexpr unsigned kElfClass32 = 1;
  constexpr unsigned kLittleEndian = 1;
  constexpr unsigned kMachineAvr = 83;  // EM_AVR
  const unsigned machine = static_cast<unsigned>(header[18] | (header[19] << 8));
  if (header[4] != kElfClass32 || header[5] != kLittleEndian || machine != kMachineAvr) {
    return "is an ELF file for another processor (machine " + std::to_string(machine) +
           "), not for the AVR (83): build the sketch with avr-gcc for the Mega 2560";
  }
  return {};
}

bool bit_set(std::uint8_t byte, unsigned bit) { return ((static_cast<unsigned>(byte) >> bit) & 1u) != 0; }

}  // namespace

struct AvrBoard::Impl {
  Wiring wiring;
  std::string elf_path;
  avr_t* avr = nullptr;
  elf_firmware_t firmware{};
  std::string log;
  BoardStats stats;

  // The join's pins and symbols.
  struct Bridge {
    m::CompareOutput pwm[2];
    m::PortBit in[2];
    std::uint16_t in_port[2];
    m::PortBit enable;
    std::uint16_t enable_port;
  };
  std::array<Bridge, 3> bridges{};
  std::array<avr_irq_t*, 3> encoder_irq{};
  std::array<m::PortBit, 3> encoder_pin{};
  // The sensors drive their pins against the pull-ups: simavr re-raises every pulled-up input to 1
  // on any write to its port (a digitalWrite on a neighbouring pin) unless the port's "external"
  // levels say otherwise, so the driven levels are kept there, per port, as well.
  struct External {
    char port = 0;
    std::uint8_t mask = 0;
    std::uint8_t value = 0;
  };
  std::array<External, 3> externals{};
  std::array<std::uint32_t, 3> vector_pc{};
  avr_irq_t* battery_irq = nullptr;
  avr_irq_t* uart_in = nullptr;
  std::uint32_t loop_pc = 0;
  std::uint32_t write_pc = 0;

  // Scheduled encoder levels, per wheel, in cycle order.
  struct PinEvent {
    std::uint64_t at;
    bool high;
  };
  std::array<std::deque<PinEvent>, 3> events;
  std::array<std::uint64_t, 3> edge_pending_since{};
  std::array<bool, 3> edge_pending{};

  // Duty integration.
  std::uint64_t next_sample = 0;
  std::uint64_t last_sample = 0;
  std::array<double, 3> duty_sum{};
  std::array<std::uint64_t, 3> enabled_cycles{};
  std::uint64_t duty_cycles = 0;
  std::array<double, 3> duty_now{};
  std::array<bool, 3> enabled_now{};

  // UART.
  std::deque<std::uint8_t> uart_queue;
  bool uart_full = false;
  std::vector<std::uint8_t> uart_out;

  // loop() passes.
  std::uint64_t pass_start = 0;
  std::uint64_t pass_first_write = 0;
  bool in_pass = false;
  std::uint16_t sp_min = m::kRamEnd;

  std::uint32_t symbol(const char* name) const {
    for (std::uint32_t i = 0; i < firmware.symbolcount; ++i) {
      if (std::strcmp(firmware.symbol[i]->symbol, name) == 0) {
        return firmware.symbol[i]->addr;
      }
    }
    return 0;
  }

  [[noreturn]] void refuse(const std::string& why) const {
    throw std::invalid_argument(elf_path + ": " + why);
  }

  double pin_level(const m::PortBit& pb, std::uint16_t port) const {
    return bit_set(avr->data[port], pb.bit) ? 1.0 : 0.0;
  }

  // The fraction of time a bridge input is high: from its compare output's waveform while the timer
  // drives the pin (COMnX = 2 or 3), else the port bit; an input pin reads as low.
  double input_duty(const m::CompareOutput& co, const m::PortBit& pb, std::uint16_t port) const {
    const std::uint8_t* d = avr->data;
    if (!bit_set(d[port - 1], pb.bit)) {
      return 0.0;  // not an output: the bridge's pull-down
    }
    const unsigned com = (d[co.tccr_a] >> (6 - 2 * co.channel)) & 3u;
    if (com < 2) {
      return pin_level(pb, port);
    }
    const unsigned a = d[co.tccr_a] & 3u;
    unsigned wgm = 0;
    double top = 0.0;
    bool fast = false;
    if (!co.sixteen_bit) {
      wgm = a | (((d[co.tccr_b] >> 3) & 1u) << 2);
      switch (wgm) {
        case 1: top = 255; break;
        case 3: top = 255; fast = true; break;
        case 5: top = d[co.ocr - co.channel]; break;  // OCRnA: B's is one above
        case 7: top = d[co.ocr - co.channel]; fast = true; break;
        default: return pin_level(pb, port);
      }
    } else {
      wgm = a | (((d[co.tccr_b] >> 3) & 3u) << 2);
      const auto word = [d](std::uint16_t lo) { return static_cast<double>(d[lo] | (d[lo + 1] << 8)); };
      const auto ocr_a = static_cast<std::uint16_t>(co.ocr - 2 * co.channel);
      switch (wgm) {
        case 1: top = 255; break;
        case 2: top = 511; break;
        case 3: top = 1023; break;
        case 5: top = 255; fast = true; break;
        case 6: top = 511; fast = true; break;
        case 7: top = 1023; fast = true; break;
        case 8: case 10: top = word(co.icr); break;
        case 9: case 11: top = word(ocr_a); break;
        case 14: top = word(co.icr); fast = true; break;
        case 15: top = word(ocr_a); fast = true; break;
        default: return pin_level(pb, port);
      }
    }
    if ((d[co.tccr_b] & 7u) == 0 || top <= 0.0) {
      return pin_level(pb, port);  // a stopped timer holds its output
    }
    const double ocr = co.sixteen_bit ? static_cast<double>(d[co.ocr] | (d[co.ocr + 1] << 8))
                                      : static_cast<double>(d[co.ocr]);
    // Fast PWM sets at BOTTOM and clears at OCR + 1; phase correct spends OCR of TOP counts each way.
    double duty = fast ? (ocr >= top ? 1.0 : (ocr + 1.0) / (top + 1.0)) : std::min(ocr, top) / top;
    return com == 3 ? 1.0 - duty : duty;
  }

  void sample_duty() {
    const std::uint64_t now = avr->cycle;
    const std::uint64_t span = now - last_sample;
    for (int i = 0; i < 3; ++i) {
      if (enabled_now[static_cast<std::size_t>(i)]) {
        duty_sum[static_cast<std::size_t>(i)] += duty_now[static_cast<std::size_t>(i)] * static_cast<double>(span);
        enabled_cycles[static_cast<std::size_t>(i)] += span;
      }
    }
    duty_cycles += span;
    last_sample = now;
    for (std::size_t i = 0; i < 3; ++i) {
      const Bridge& b = bridges[i];
      enabled_now[i] = bit_set(avr->data[b.enable_port - 1], b.enable.bit) &&
                       pin_level(b.enable, b.enable_port) > 0.5;
      duty_now[i] = input_duty(b.pwm[0], b.in[0], b.in_port[0]) -
                    input_duty(b.pwm[1], b.in[1], b.in_port[1]);
    }
  }

  void feed_uart() {
    while (!uart_full && !uart_queue.empty()) {
      const std::uint8_t byte = uart_queue.front();
      uart_queue.pop_front();
      avr_raise_irq(uart_in, byte);
    }
  }

  void drive_encoder(std::size_t w, bool high) {
    const m::PortBit pb = encoder_pin[w];
    for (External& e : externals) {
      if (e.port != pb.port) {
        continue;
      }
      const auto bit = static_cast<std::uint8_t>(1u << pb.bit);
      e.value = static_cast<std::uint8_t>(high ? (e.value | bit) : (e.value & ~bit));
      avr_ioport_external_t ext{};
      ext.name = static_cast<unsigned long>(e.port) & 0x7f;
      ext.mask = e.mask;
      ext.value = e.value;
      avr_ioctl(avr, static_cast<std::uint32_t>(AVR_IOCTL_IOPORT_SET_EXTERNAL(e.port)), &ext);
      break;
    }
    avr_raise_irq(encoder_irq[w], high ? 1 : 0);
  }

  void apply_events() {
    for (std::size_t w = 0; w < 3; ++w) {
      while (!events[w].empty() && events[w].front().at <= avr->cycle) {
        const PinEvent e = events[w].front();
        events[w].pop_front();
        if (e.high && encoder_irq[w]->value == 0) {
          if (edge_pending[w]) {
            ++stats.edges_missed;  // the flag was still set: the chip merges the two
          }
          edge_pending[w] = true;
          edge_pending_since[w] = avr->cycle;
        }
        drive_encoder(w, e.high);
      }
    }
  }

  std::uint64_t next_event() const {
    std::uint64_t next = std::numeric_limits<std::uint64_t>::max();
    for (const auto& queue : events) {
      if (!queue.empty()) {
        next = std::min(next, queue.front().at);
      }
    }
    return next;
  }

  static void on_uart_byte(avr_irq_t* /*irq*/, uint32_t value, void* param) {
    auto* impl = static_cast<Impl*>(param);
    impl->uart_out.push_back(static_cast<std::uint8_t>(value));
    ++impl->stats.uart_bytes_out;
  }
  static void on_uart_xoff(avr_irq_t* /*irq*/, uint32_t value, void* param) {
    static_cast<Impl*>(param)->uart_full = value != 0;
  }
  static void on_uart_xon(avr_irq_t* /*irq*/, uint32_t value, void* param) {
    if (value != 0) {
      static_cast<Impl*>(param)->uart_full = false;
    }
  }

  void observe(std::uint32_t pc) {
    if (pc == loop_pc) {
      if (in_pass && pass_first_write != 0) {
        const std::uint64_t compute = pass_first_write - pass_start;
        stats.tick_cycles_max = std::max(stats.tick_cycles_max, compute);
        stats.tick_cycles_sum += compute;
        ++stats.ticks;
      }
      in_pass = true;
      pass_start = avr->cycle;
      pass_first_write = 0;
      ++stats.loop_iterations;
    } else if (pc == write_pc) {
      if (in_pass && pass_first_write == 0) {
        pass_first_write = avr->cycle;
      }
    } else {
      for (std::size_t w = 0; w < 3; ++w) {
        if (pc == vector_pc[w] && edge_pending[w]) {
          const std::uint64_t latency = avr->cycle - edge_pending_since[w];
          stats.edge_latency_max = std::max(stats.edge_latency_max, latency);
          stats.edge_latency_sum += latency;
          ++stats.edges;
          edge_pending[w] = false;
        }
      }
    }
  }
};

AvrBoard::AvrBoard(const std::string& elf_path, Wiring wiring) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.wiring = wiring;
  s.elf_path = elf_path;
  if (const std::string wrong = not_an_avr_elf(elf_path); !wrong.empty()) {
    s.refuse(wrong);
  }
  avr_global_logger_set(board_logger);
  t_log = &s.log;
  if (elf_read_firmware(elf_path.c_str(), &s.firmware) != 0 || s.firmware.flashsize == 0) {
    t_log = nullptr;
    s.refuse("cannot be read as an AVR ELF file (the sketch built for the Mega 2560)");
  }
  t_log = nullptr;
  s.loop_pc = s.symbol("loop");
  s.write_pc = s.symbol("_ZN14HardwareSerial5writeEh");
  if (s.loop_pc == 0 || s.write_pc == 0) {
    s.refuse("has no symbol loop() or HardwareSerial::write(uint8_t): an Arduino sketch that uses "
             "Serial, with its symbols (not stripped: the join finds loop, the serial writes and the "
             "interrupt handlers by name)");
  }
  for (std::size_t w = 0; w < 3; ++w) {
    const int pin = wiring.encoder_a[w];
    const auto interrupt = m::external_interrupt(pin);
    if (!interrupt) {
      s.refuse("wiring.encoder_a " + pin_text(pin) + " is not an interrupt pin (2, 3, 18, 19, 20, 21)");
    }
    const std::string vector = "__vector_" + std::to_string(*interrupt + 1);
    s.vector_pc[w] = s.symbol(vector.c_str());
    if (s.vector_pc[w] == 0) {
      s.refuse("has no handler for INT" + std::to_string(*interrupt) + " (" + vector + ", " +
               pin_text(pin) + "): the sketch does not attach an interrupt to encoder " +
               std::to_string(w));
    }
    Impl::Bridge& b = s.bridges[w];
    const int ins[2] = {wiring.in1[w], wiring.in2[w]};
    for (int k = 0; k < 2; ++k) {
      const auto co = m::compare_output(ins[k]);
      if (!co || ins[k] < 0 || ins[k] >= m::kPins) {
        s.refuse(std::string(k == 0 ? "wiring.in1 " : "wiring.in2 ") + pin_text(ins[k]) +
                 " has no PWM (2-13, 44-46)");
      }
      b.pwm[k] = *co;
      b.in[k] = m::kPinPort[static_cast<std::size_t>(ins[k])];
      b.in_port[k] = *m::port_register(b.in[k].port);
    }
    if (wiring.enable[w] < 0 || wiring.enable[w] >= m::kPins) {
      s.refuse("wiring.enable " + pin_text(wiring.enable[w]) + " is not a pin of the Mega (0-69)");
    }
    b.enable = m::kPinPort[static_cast<std::size_t>(wiring.enable[w])];
    b.enable_port = *m::port_register(b.enable.port);
  }
  const auto channel = m::adc_channel(wiring.battery);
  if (!channel) {
    s.refuse("wiring.battery " + pin_text(wiring.battery) + " is not an analog pin (A0-A15: 54-69)");
  }

  s.avr = avr_make_mcu_by_name("atmega2560");
  if (s.avr == nullptr) {
    s.refuse("simavr has no ATmega2560 core");
  }
  avr_init(s.avr);
  s.avr->log = LOG_ERROR;
  if (s.firmware.frequency == 0) {
    s.firmware.frequency = m::kClockHz;
  }
  s.avr->vcc = s.avr->avcc = s.avr->aref = 5000;
  avr_load_firmware(s.avr, &s.firmware);
  s.avr->frequency = m::kClockHz;

  for (std::size_t w = 0; w < 3; ++w) {
    const m::PortBit pb = m::kPinPort[static_cast<std::size_t>(wiring.encoder_a[w])];
    s.encoder_pin[w] = pb;
    for (Impl::External& e : s.externals) {
      if (e.port == 0 || e.port == pb.port) {
        e.port = pb.port;
        e.mask = static_cast<std::uint8_t>(e.mask | (1u << pb.bit));
        break;
      }
    }
    s.encoder_irq[w] = avr_io_getirq(s.avr, static_cast<std::uint32_t>(AVR_IOCTL_IOPORT_GETIRQ(pb.port)), pb.bit);
  }
  s.battery_irq = avr_io_getirq(s.avr, static_cast<std::uint32_t>(AVR_IOCTL_ADC_GETIRQ), ADC_IRQ_ADC0 + *channel);
  s.uart_in = avr_io_getirq(s.avr, kUart0, UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(s.avr, kUart0, UART_IRQ_OUTPUT),
                          Impl::on_uart_byte, &s);
  avr_irq_register_notify(avr_io_getirq(s.avr, kUart0, UART_IRQ_OUT_XOFF),
                          Impl::on_uart_xoff, &s);
  avr_irq_register_notify(avr_io_getirq(s.avr, kUart0, UART_IRQ_OUT_XON),
                          Impl::on_uart_xon, &s);
  // simavr prints every line a UART sends on its console: the frames are binary.
  std::uint32_t flags = 0;
  avr_ioctl(s.avr, static_cast<std::uint32_t>(AVR_IOCTL_UART_GET_FLAGS('0')), &flags);
  flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_STDIO);
  avr_ioctl(s.avr, static_cast<std::uint32_t>(AVR_IOCTL_UART_SET_FLAGS('0')), &flags);

  // simavr polls a pin held low every cycle while its interrupt is in level mode (the reset state,
  // before attachInterrupt) and goes on polling after the sketch switches it to an edge: a wheel at
  // rest with its sensor low made the emulation three times slower. The sketch attaches RISING; a
  // sketch that attached LOW would see one interrupt per falling edge here, not a stream.
  for (std::size_t w = 0; w < 3; ++w) {
    avr_extint_set_strict_lvl_trig(
        s.avr, static_cast<std::uint8_t>(*m::external_interrupt(wiring.encoder_a[w])), 0);
  }
  const std::uint32_t end = s.symbol("_end");
  s.stats.static_ram_bytes = end > kDataSpace ? static_cast<int>(end - kDataSpace - 0x200) : 0;
  set_battery_v(12.0);
}

AvrBoard::~AvrBoard() {
  Impl& s = *impl_;
  if (s.avr != nullptr) {
    avr_terminate(s.avr);
    std::free(s.avr);
  }
  for (std::uint32_t i = 0; i < s.firmware.symbolcount; ++i) {
    std::free(s.firmware.symbol[i]);
  }
  std::free(s.firmware.symbol);
  std::free(s.firmware.flash);
  std::free(s.firmware.eeprom);
}

std::uint64_t AvrBoard::cycle() const noexcept { return impl_->avr->cycle; }

bool AvrBoard::run_until(std::uint64_t until) {
  Impl& s = *impl_;
  avr_t* avr = s.avr;
  t_log = &s.log;
  bool ok = true;
  // The next cycle at which a pin changes or the duty is sampled: the queues only change between
  // calls, so it is recomputed when it comes, not every instruction.
  std::uint64_t due = std::min(s.next_event(), s.next_sample);
  while (avr->cycle < until) {
    if (avr->cycle >= due) {
      s.apply_events();
      if (avr->cycle >= s.next_sample) {
        s.sample_duty();
        s.next_sample = avr->cycle + kDutySampleCycles;
      }
      due = std::min(s.next_event(), s.next_sample);
    }
    s.feed_uart();
    const int state = avr_run(avr);
    if (state == cpu_Done || state == cpu_Crashed) {
      ok = false;
      break;
    }
    s.observe(avr->pc);
    const auto sp = static_cast<std::uint16_t>(avr->data[mega2560::kSpl] | (avr->data[mega2560::kSph] << 8));
    s.sp_min = std::min(s.sp_min, sp);
  }
  s.stats.cycles = avr->cycle;
  s.stats.stack_bytes_max = mega2560::kRamEnd - s.sp_min;
  t_log = nullptr;
  return ok;
}

void AvrBoard::set_encoder_level(int wheel, bool high) {
  impl_->drive_encoder(static_cast<std::size_t>(wheel), high);
}

void AvrBoard::schedule_encoder(int wheel, bool high, std::uint64_t at) {
  impl_->events[static_cast<std::size_t>(wheel)].push_back({at, high});
}

void AvrBoard::set_battery_v(double battery_v) {
  const double mv = std::clamp(battery_v / impl_->wiring.battery_divider * 1000.0, 0.0, 5000.0);
  avr_raise_irq(impl_->battery_irq, static_cast<std::uint32_t>(std::lround(mv)));
}

void AvrBoard::uart_send(const std::uint8_t* data, std::size_t n) {
  impl_->uart_queue.insert(impl_->uart_queue.end(), data, data + n);
}

void AvrBoard::take_uart_output(std::vector<std::uint8_t>& bytes) {
  bytes.clear();
  bytes.swap(impl_->uart_out);
}

std::array<double, 3> AvrBoard::take_duty() {
  Impl& s = *impl_;
  s.sample_duty();
  std::array<double, 3> duty{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (s.duty_cycles == 0) {
      duty[i] = s.enabled_now[i] ? s.duty_now[i] : std::numeric_limits<double>::quiet_NaN();
    } else if (s.enabled_cycles[i] * 2 < s.duty_cycles) {
      duty[i] = std::numeric_limits<double>::quiet_NaN();  // disabled for most of it: open
    } else {
      duty[i] = s.duty_sum[i] / static_cast<double>(s.enabled_cycles[i]);
    }
    s.duty_sum[i] = 0.0;
    s.enabled_cycles[i] = 0;
  }
  s.duty_cycles = 0;
  return duty;
}

std::uint32_t AvrBoard::symbol(const std::string& name) const {
  const std::uint32_t address = impl_->symbol(name.c_str());
  return address >= kDataSpace ? address - kDataSpace : address;
}

std::vector<std::uint8_t> AvrBoard::read_data(std::uint32_t address, std::size_t n) const {
  std::vector<std::uint8_t> out(n, 0);
  for (std::size_t i = 0; i < n && address + i <= mega2560::kRamEnd; ++i) {
    out[i] = impl_->avr->data[address + i];
  }
  return out;
}

const BoardStats& AvrBoard::stats() const noexcept { return impl_->stats; }
const Wiring& AvrBoard::wiring() const noexcept { return impl_->wiring; }

}  // namespace omni::avr
