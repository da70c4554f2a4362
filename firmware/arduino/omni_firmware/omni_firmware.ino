// omnibench robot firmware: encoders on interrupts, slow-decay PWM for L298N-class bridges, the
// portable firmware core (include/omni/firmware, the code the simulator runs), and the serial
// protocol of docs/serial-protocol.md to omni-bridge.
//
// Build: copy include/omni into this sketch's src/ folder (so that src/omni/firmware/ holds the
// headers), select an Arduino Mega 2560, upload. tests/firmware/arduino_build.sh does the same build
// with Debian's avr-gcc in CI.

#include <Arduino.h>

#include "pins.hpp"
#include "robot.hpp"
#include "src/omni/firmware/firmware_core.hpp"
#include "src/omni/firmware/serial_codec.hpp"

namespace fw = omni::firmware;

namespace {

volatile int32_t g_counts[3] = {0, 0, 0};
volatile int8_t g_direction[3] = {1, 1, 1};  // sign of the last PWM, for single-channel sensors

void count(int wheel) {
  int8_t step = g_direction[wheel];
  if (pins::kEncoderB[wheel] != 0xFF) {
    step = digitalRead(pins::kEncoderB[wheel]) == HIGH ? -1 : 1;
  }
  g_counts[wheel] += step;
}
void on_edge_0() { count(0); }
void on_edge_1() { count(1); }
void on_edge_2() { count(2); }

// The HAL the firmware core runs on, as the simulator's is.
struct ArduinoHal {
  void read_counts(int32_t counts[3]) {
    noInterrupts();  // a 32-bit read is four bytes on the AVR: do not let an edge tear it
    for (int i = 0; i < 3; ++i) {
      counts[i] = g_counts[i];
    }
    interrupts();
  }
  void write_pwm(const int16_t pwm[3]) {
    for (int i = 0; i < 3; ++i) {
      const int16_t u = pwm[i];
      if (u != 0) {
        g_direction[i] = u > 0 ? 1 : -1;
      }
      // Slow decay: PWM on one input, the other low; at zero both low, which brakes the motor.
      analogWrite(pins::kIn1[i], u > 0 ? u : 0);
      analogWrite(pins::kIn2[i], u < 0 ? -u : 0);
    }
  }
  uint32_t micros() { return ::micros(); }
  float battery_v() { return static_cast<float>(analogRead(pins::kBattery)) * pins::kBatteryScale; }
};

ArduinoHal g_hal;
fw::FirmwareCore<float, ArduinoHal>* g_core = nullptr;
fw::serial::FrameDecoder g_decoder;
uint8_t g_frame[fw::serial::kMaxEncoded];
uint16_t g_kicks = 0;          // the firmware's kicks the solenoid has struck
bool g_kicking = false;        // the solenoid is on ...
unsigned long g_kick_us = 0;   // ... since then

}  // namespace

void setup() {
  for (int i = 0; i < 3; ++i) {
    pinMode(pins::kEncoderA[i], INPUT_PULLUP);
    if (pins::kEncoderB[i] != 0xFF) {
      pinMode(pins::kEncoderB[i], INPUT_PULLUP);
    }
    pinMode(pins::kIn1[i], OUTPUT);
    pinMode(pins::kIn2[i], OUTPUT);
    pinMode(pins::kEnable[i], OUTPUT);
    digitalWrite(pins::kEnable[i], HIGH);
  }
  pinMode(pins::kKicker, OUTPUT);
  digitalWrite(pins::kKicker, LOW);
  attachInterrupt(digitalPinToInterrupt(pins::kEncoderA[0]), on_edge_0, RISING);
  attachInterrupt(digitalPinToInterrupt(pins::kEncoderA[1]), on_edge_1, RISING);
  attachInterrupt(digitalPinToInterrupt(pins::kEncoderA[2]), on_edge_2, RISING);
  Serial.begin(pins::kBaud);
  // Constructed once, here, with the configuration checked: no heap, no exceptions.
  static fw::FirmwareCore<float, ArduinoHal> core(robot::firmware_config(), g_hal);
  g_core = &core;
}

// What a frame from omni-bridge asks of the firmware core (fw::serial::dispatch).
struct CoreTarget {
  void on_command(const fw::Command<float>& command) { (void)g_core->on_command(command); }
  void set_gains(float kp, float ki) { (void)g_core->set_gains(kp, ki); }
  void set_period(float period_s) { (void)g_core->set_period(period_s); }
  void on_waypoints(uint8_t first, uint8_t count, const float (*xy)[2], uint8_t n) {
    (void)g_core->on_waypoints(first, count, xy, n);
  }
  void set_pose(float x, float y, float theta) { (void)g_core->set_pose(x, y, theta); }
};

void loop() {
  CoreTarget target;
  while (Serial.available() > 0) {
    if (g_decoder.feed(static_cast<uint8_t>(Serial.read()))) {
      (void)fw::serial::dispatch<float>(g_decoder, target);
    }
  }
  if (g_core->poll()) {
    const int n = fw::serial::encode_telemetry(g_core->telemetry(), g_frame);
    Serial.write(g_frame, static_cast<size_t>(n));
    g_core->finish_tick();  // the odometry's step and the tracker: after the frame is on its way
    // The firmware fired its kicker at this tick (its kicks moved on): the solenoid's pulse.
    if (g_core->telemetry().kicks != g_kicks) {
      g_kicks = g_core->telemetry().kicks;
      digitalWrite(pins::kKicker, HIGH);
      g_kicking = true;
      g_kick_us = micros();
    }
  }
  if (g_kicking && micros() - g_kick_us >= pins::kKickPulseUs) {
    digitalWrite(pins::kKicker, LOW);
    g_kicking = false;
  }
}
