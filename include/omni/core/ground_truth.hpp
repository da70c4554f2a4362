#pragma once
// What only a simulator knows about its robot at the instant of a firmware tick: the one type the
// plant fills, the links carry (link::TruthSample) and the bench's metrics read.

#include <array>
#include <cstdint>

#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"

namespace omni {

struct GroundTruth {
  std::uint64_t time_us = 0;                    ///< the simulator's clock
  Pose2 X_WB;                                   ///< pose of the body frame in the world
  Twist2 twist_B;                               ///< its velocity, body frame
  std::array<double, kNumWheels> wheel_speed_rad_s{};  ///< true wheel spin rates
  std::array<double, kNumWheels> slip_m_s{};    ///< r omega minus ground speed along each drive direction
  std::array<double, kNumWheels> current_a{};   ///< motor currents
  std::array<double, kNumWheels> voltage_v{};   ///< motor terminal voltages
  double energy_j = 0.0;                        ///< electrical energy drawn since the start
  bool contact = false;                         ///< the chassis touches a wall or an obstacle
  double contact_impulse_n_s = 0.0;             ///< normal impulse of those contacts since the start
};

}  // namespace omni
