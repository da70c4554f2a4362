#pragma once
// Pin map of the robot: an Arduino Mega 2560, L298N-class H-bridges driven sign-magnitude with slow
// decay (enable held high, PWM on IN1 forward or IN2 backward, the other input low, so that the
// off phase and zero duty brake the motor: the simulator's `motor.zero_pwm: brake`), one Hall
// channel per motor on an interrupt pin, the battery through a divider on A0. Change this file, and
// only this file, for another wiring.

#include <Arduino.h>

namespace pins {

// Encoders: one Hall channel per motor on interrupt-capable pins (Mega: 2, 3, 18, 19, 20, 21).
static const uint8_t kEncoderA[3] = {2, 3, 18};
// Optional second channel for direction (quadrature); 0xFF: none, the direction then follows the
// sign of the PWM last written, as a single-channel sensor cannot tell it.
static const uint8_t kEncoderB[3] = {0xFF, 0xFF, 0xFF};

// H-bridges: IN1/IN2 on PWM-capable pins (Mega: 4-13, 44-46), enable held high.
static const uint8_t kIn1[3] = {4, 6, 8};
static const uint8_t kIn2[3] = {5, 7, 9};
static const uint8_t kEnable[3] = {22, 24, 26};

// Battery: A0 through a divider of ratio (R1 + R2) / R2 = 3.0 (12 V -> 4 V), 5 V reference.
static const uint8_t kBattery = A0;
static const float kBatteryScale = 5.0f / 1023.0f * 3.0f;

// Kicker: the gate of the solenoid's MOSFET, high for kKickPulseUs when the firmware fires
// (robot.hpp's kick_recharge_s above 0; without a kicker the pin stays low).
static const uint8_t kKicker = 30;
static const unsigned long kKickPulseUs = 10000;

static const unsigned long kBaud = 115200;

}  // namespace pins
