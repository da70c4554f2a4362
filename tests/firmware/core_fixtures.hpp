#pragma once
// What the firmware core's tests share: the paper robot's maps for a FirmwareConfig and its
// configurations with and without the motion modes, and a HAL whose encoders count the wheel angles
// a test turns (quantised as the robot's are), with the core on it.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "omni/core/kinematics.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/motion/settings.hpp"

namespace omni::firmware::testing {

/// The paper geometry's twist map (wheel speeds from a body twist) and odometry map (body
/// displacement from count increments) in c.
inline void set_paper_maps(FirmwareConfig<double>& c) {
  const OmniKinematics kin;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c.twist_map.m[i][j] = kin.inverse_matrix()(i, j);
      c.odometry_map.m[i][j] = kin.forward_matrix()(i, j) * 2.0 * std::numbers::pi / c.counts_per_rev;
    }
  }
}

/// The paper robot's firmware configuration: its maps (set_paper_maps), the rest the defaults; the
/// motion modes off.
inline FirmwareConfig<double> paper_config() {
  FirmwareConfig<double> c;
  set_paper_maps(c);
  return c;
}

/// paper_config() with the motion modes on: the default motion settings at its period, without the
/// lead (it makes up for the wheels' lag, which the tests' plants do not have).
inline FirmwareConfig<double> paper_motion_config() {
  FirmwareConfig<double> c = paper_config();
  motion::Settings settings;
  settings.lead_s = 0.0;
  c.motion = settings.follower<double>(c.period_s);
  return c;
}

/// Wheel angles a test turns, counted by floor(angle / 2 pi x counts_per_rev); the last PWM kept.
struct AngleHal {
  double angle[3] = {0.0, 0.0, 0.0};  // wheel angles, rad
  int16_t pwm[3] = {0, 0, 0};
  uint32_t now_us = 0;
  double counts_per_rev = 550.0;
  void read_counts(int32_t out[3]) {
    for (int i = 0; i < 3; ++i) {
      out[i] = static_cast<int32_t>(std::floor(angle[i] / (2.0 * std::numbers::pi) * counts_per_rev));
    }
  }
  void write_pwm(const int16_t in[3]) {
    for (int i = 0; i < 3; ++i) {
      pwm[i] = in[i];
    }
  }
  uint32_t micros() { return now_us; }
  double battery_v() { return 12.0; }
};

/// The firmware core on wheels a test turns.
using AngleCore = FirmwareCore<double, AngleHal>;

}  // namespace omni::firmware::testing
