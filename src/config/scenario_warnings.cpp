#include "omni/config/scenario_warnings.hpp"

#include <algorithm>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "omni/core/checks.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/plant/controllers.hpp"

namespace omni::config {
namespace {

// |phi_dot_i| asked of each wheel by a segment; for a world twist the most over all headings: the
// body twist is (R(-theta) v, omega), so row i gives |(m_i0, m_i1) . R(-theta) v + m_i2 omega|,
// largest at |(m_i0, m_i1)| |v| + |m_i2 omega|.
WheelVector asked(const bench::Segment& s, const OmniKinematics& kinematics) {
  const Twist2 twist{s.values[0], s.values[1], s.values[2]};
  switch (s.command) {
    case bench::CommandKind::kWheelSpeeds:
      return WheelVector(s.values[0], s.values[1], s.values[2]).cwiseAbs();
    case bench::CommandKind::kBodyTwist:
      return kinematics.wheel_speeds(twist).cwiseAbs();
    case bench::CommandKind::kWorldTwist: {
      const Eigen::Matrix3d& m = kinematics.inverse_matrix();
      const double speed = std::hypot(twist.vx, twist.vy);
      WheelVector out;
      for (int i = 0; i < kNumWheels; ++i) {
        out(i) = std::hypot(m(i, 0), m(i, 1)) * speed + std::abs(m(i, 2) * twist.omega);
      }
      return out;
    }
    case bench::CommandKind::kStop:
    case bench::CommandKind::kRawPwm:
    case bench::CommandKind::kGoto:  // the plan keeps to the motion limits (below)
    case bench::CommandKind::kPath:
    case bench::CommandKind::kCircle:
    case bench::CommandKind::kFigureEight:
    case bench::CommandKind::kIntercept:
      break;
  }
  return WheelVector::Zero();
}

// A heading in radians where the key wants degrees: 1.5708 for 90 deg and the like (a multiple of
// 45 deg, written in radians, not a whole number).
void check_degrees(const std::string& key, double theta_deg, const char* what, std::vector<plant::ConfigWarning>& out) {
  if (theta_deg == std::round(theta_deg)) {
    return;
  }
  const double eighths = theta_deg / (std::numbers::pi / 4.0);
  if (std::abs(theta_deg) <= 2.0 * std::numbers::pi + 1e-3 && std::round(eighths) != 0.0 &&
      std::abs(eighths - std::round(eighths)) < 1e-3) {
    out.push_back({key, format_value(theta_deg) + " deg is " + plant::warning_number(std::round(eighths) * 45.0) +
                            " deg written in radians? The key is in degrees: as written " + what + " is " +
                            format_value(theta_deg) + " deg"});
  }
}

// How far beyond the motor's top speed a segment may ask a wheel before it is warned of: the paper's
// Table 3 asks its motors' no-load speed on purpose, which their friction keeps them a little under.
constexpr double kBeyondTopSpeed = 1.1;

void check_sequence(const std::string& path, const std::vector<bench::Segment>& sequence,
                    const OmniKinematics& kinematics, double max_rad_s, double top_rad_s,
                    const motion::Settings& motion, std::vector<plant::ConfigWarning>& out) {
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const bench::Segment& s = sequence[i];
    const bool has_speed = s.command == bench::CommandKind::kPath || s.command == bench::CommandKind::kCircle ||
                           s.command == bench::CommandKind::kFigureEight;
    const double v_max = motion.limits().v_max;
    const std::string here = path + "[" + std::to_string(i) + "]." + bench::to_string(s.command);
    const auto too_fast = [&](const char* key, double speed) {
      out.push_back({here + "." + key,
                     plant::warning_number(speed) + " m/s is above what the robot's plans keep to, (1 - motion.margin) x motion.top_speed_mps = " +
                         plant::warning_number(v_max) + " m/s: the reference runs at " + plant::warning_number(v_max) + " m/s"});
    };
    if (has_speed && s.motion.speed_mps > v_max) {
      too_fast("speed_mps", s.motion.speed_mps);
    }
    if (s.command == bench::CommandKind::kPath && s.motion.corner_speed_mps > v_max) {
      too_fast("corner_speed_mps", s.motion.corner_speed_mps);
    }
    if (s.command == bench::CommandKind::kGoto) {
      check_degrees(here + ".theta_deg", s.motion.theta_deg, "the goal heading", out);
    }
    const std::string until = path + "[" + std::to_string(i) + "].until";
    if (s.until.kind == bench::EndKind::kTurned) {
      check_degrees(until + ".theta_deg", s.until.value, "the turn", out);
    }
    if (s.until.kind == bench::EndKind::kDuration && s.until.timeout_s < s.until.value) {
      out.push_back({until + ".timeout_s", plant::warning_number(s.until.timeout_s) + " s is shorter than its duration_s " +
                                               plant::warning_number(s.until.value) + " s: the segment ends there, timed out, "
                                               "every run (leave timeout_s out: a duration ends its segment itself)"});
    }
    const WheelVector speeds = asked(s, kinematics);
    int wheel = 0;
    const double peak = speeds.maxCoeff(&wheel);
    std::string what = bench::to_string(s.command);
    what += " (" + plant::warning_number(s.values[0]) + ", " + plant::warning_number(s.values[1]) + ", " + plant::warning_number(s.values[2]) + ")";
    // What the firmware passes on (it scales a setpoint beyond its limit back), against the motor.
    const double passed = std::min(peak, max_rad_s);
    if (passed > kBeyondTopSpeed * top_rad_s) {
      out.push_back({path + "[" + std::to_string(i) + "].values",
                     what + " asks wheel " + std::to_string(wheel + 1) + " for " + plant::warning_number(passed) +
                         " rad/s" + (s.command == bench::CommandKind::kWorldTwist ? " at the worst heading" : "") +
                         (passed < peak ? " (as the firmware scales it)" : "") +
                         ", beyond what its motor turns at full PWM, " + plant::warning_number(top_rad_s) +
                         " rad/s (sim.battery_v, the motor and its friction): the wheels saturate, each at its "
                         "own speed, and the robot does not drive the twist asked"});
    }
    if (!(peak > max_rad_s)) {
      continue;
    }
    out.push_back(
        {path + "[" + std::to_string(i) + "].values",
         what + " asks wheel " + std::to_string(wheel + 1) + " for " + plant::warning_number(peak) + " rad/s" +
             (s.command == bench::CommandKind::kWorldTwist ? " at the worst heading" : "") +
             ", beyond the robot's firmware.max_wheel_speed_rad_s = " + plant::warning_number(max_rad_s) +
             ": the firmware scales all three back by " + plant::warning_number(max_rad_s / peak)});
  }
}

}  // namespace

std::vector<plant::ConfigWarning> scenario_warnings(const bench::Scenario& scenario,
                                                    const plant::RobotConfig& robot) {
  const OmniKinematics kinematics(robot.geometry);
  const double max_rad_s = robot.firmware.max_wheel_speed_rad_s;
  const double top_rad_s = plant::top_wheel_speed(robot);
  std::vector<plant::ConfigWarning> out;
  check_sequence("sequence", scenario.sequence, kinematics, max_rad_s, top_rad_s, robot.motion, out);
  for (std::size_t i = 0; i < scenario.cases.size(); ++i) {
    check_sequence("cases[" + std::to_string(i) + "].sequence", scenario.cases[i].sequence,
                   kinematics, max_rad_s, top_rad_s, robot.motion, out);
  }
  // A team's members, on the scenario's robot (a member of its own robot file is judged on this
  // one too: the warnings are of the scenario).
  for (std::size_t i = 0; i < scenario.team.size(); ++i) {
    const std::string here = "team[" + std::to_string(i) + "]";
    check_sequence(here + ".sequence", scenario.team[i].sequence, kinematics, max_rad_s, top_rad_s, robot.motion, out);
    if (scenario.team[i].start_pose) {
      check_degrees(here + ".start_pose.theta_deg", scenario.team[i].start_pose->theta_deg, "the start heading", out);
    }
  }
  // A body controller of one's own is the firmware's: motion tracked on the bench does not use it.
  if (robot.firmware.body_controller != plant::kBuiltInBodyController) {
    const auto moves = [](const std::vector<bench::Segment>& sequence) {
      return std::any_of(sequence.begin(), sequence.end(),
                         [](const bench::Segment& s) { return bench::is_motion(s.command); });
    };
    bool unused = scenario.cases.empty() && scenario.tracker == bench::Tracker::kBench &&
                  moves(scenario.sequence);
    for (const bench::Case& c : scenario.cases) {
      unused = unused || (c.overrides.tracker.value_or(scenario.tracker) == bench::Tracker::kBench &&
                          moves(c.sequence.empty() ? scenario.sequence : c.sequence));
    }
    if (unused) {
      out.push_back({"tracker", "the robot's firmware.body_controller '" + robot.firmware.body_controller +
                                    "' tracks the motion modes the robot runs itself; this scenario "
                                    "tracks on the bench (tracker: bench), with the bench's own tracker: "
                                    "give tracker: robot to run it"});
    }
  }
  return out;
}

}  // namespace omni::config
