// simavr's functions that omnibench calls (simavr/*.h), each forwarding to libsimavr's own, which
// the first call loads (omni/ondemand/library.hpp).
#include <simavr/avr_extint.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>

#include "omni/ondemand/library.hpp"

extern "C" {

avr_t* avr_make_mcu_by_name(const char* name) {
  static auto* const real =
      omni::ondemand::simavr().function<decltype(avr_make_mcu_by_name)>("avr_make_mcu_by_name");
  return real(name);
}

int avr_init(avr_t* avr) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_init)>("avr_init");
  return real(avr);
}

int avr_run(avr_t* avr) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_run)>("avr_run");
  return real(avr);
}

void avr_terminate(avr_t* avr) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_terminate)>("avr_terminate");
  real(avr);
}

void avr_global_logger_set(avr_logger_p logger) {
  static auto* const real =
      omni::ondemand::simavr().function<decltype(avr_global_logger_set)>("avr_global_logger_set");
  real(logger);
}

int elf_read_firmware(const char* file, elf_firmware_t* firmware) {
  static auto* const real = omni::ondemand::simavr().function<decltype(elf_read_firmware)>("elf_read_firmware");
  return real(file, firmware);
}

void avr_load_firmware(avr_t* avr, elf_firmware_t* firmware) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_load_firmware)>("avr_load_firmware");
  real(avr, firmware);
}

int avr_ioctl(avr_t* avr, uint32_t ctl, void* io_param) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_ioctl)>("avr_ioctl");
  return real(avr, ctl, io_param);
}

struct avr_irq_t* avr_io_getirq(avr_t* avr, uint32_t ctl, int index) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_io_getirq)>("avr_io_getirq");
  return real(avr, ctl, index);
}

void avr_raise_irq(avr_irq_t* irq, uint32_t value) {
  static auto* const real = omni::ondemand::simavr().function<decltype(avr_raise_irq)>("avr_raise_irq");
  real(irq, value);
}

void avr_irq_register_notify(avr_irq_t* irq, avr_irq_notify_t notify, void* param) {
  static auto* const real =
      omni::ondemand::simavr().function<decltype(avr_irq_register_notify)>("avr_irq_register_notify");
  real(irq, notify, param);
}

void avr_extint_set_strict_lvl_trig(avr_t* avr, uint8_t extint_no, uint8_t strict) {
  static auto* const real =
      omni::ondemand::simavr().function<decltype(avr_extint_set_strict_lvl_trig)>("avr_extint_set_strict_lvl_trig");
  real(avr, extint_no, strict);
}

}  // extern "C"
