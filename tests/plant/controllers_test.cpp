// Controllers of one's own in the simulated robot (omni/plant/controllers.hpp): registered by name,
// chosen and parametrised by the robot's firmware settings, refused with the field named when the
// name or a parameter is wrong; the PI registered as one's own runs the robot to the same numbers.
#include "omni/plant/controllers.hpp"

#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omni/core/checks.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/firmware/velocity_pi.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/plant/sim_robot.hpp"

namespace omni::plant {
namespace {

using firmware::Mode;
using ::testing::HasSubstr;

// The built-in PI as a user writes it, with a feedforward term kff x setpoint (0: the PI itself).
struct PiFeedforward final : firmware::WheelController<double> {
  explicit PiFeedforward(double kff_) : kff(kff_) {}
  double kff;
  firmware::VelocityPi<double> pi[3] = {firmware::VelocityPi<double>({}),
                                        firmware::VelocityPi<double>({}),
                                        firmware::VelocityPi<double>({})};
  void step(const firmware::WheelControlInput<double>& in, double pwm_out[3]) override {
    for (int i = 0; i < 3; ++i) {
      pi[i].set_gains(in.kp, in.ki);
      pwm_out[i] = pi[i].step(in.setpoint_rad_s[i], in.measured_rad_s[i]) + kff * in.setpoint_rad_s[i];
    }
  }
  void reset() override {
    for (auto& p : pi) {
      p.reset();
    }
  }
};

WheelControllerKind pi_ff(const std::string& name) {
  return {name, "PI with feedforward",
          {{"kff", 0.0, 0.0, 20.0, "PWM counts per rad/s", "feedforward gain"}},
          [](const ControllerParams& p, const RobotConfig&) {
            return std::make_shared<PiFeedforward>(p.at("kff"));
          }};
}

std::string refusal(const RobotConfig& c) {
  try {
    validate(c);
  } catch (const ConfigError& e) {
    return e.field() + " | " + e.what();
  }
  return "accepted";
}

TEST(ControllersTest, TheBuiltInOnesAreAlwaysThereAndOthersOnlyOnceRegistered) {
  EXPECT_EQ(wheel_controller_names().front(), "pi");
  EXPECT_EQ(body_controller_names().front(), "track");
  RobotConfig c;
  c.firmware.wheel_controller = "pi-ff-a";
  EXPECT_THAT(refusal(c), HasSubstr("firmware.wheel_controller | "));
  EXPECT_THAT(refusal(c), HasSubstr("'pi-ff-a' is not a controller this program knows (it knows pi"));
  register_wheel_controller(pi_ff("pi-ff-a"));
  EXPECT_EQ(refusal(c), "accepted");
  EXPECT_THAT(wheel_controller_names(), ::testing::Contains("pi-ff-a"));
  c.firmware.body_controller = "mine";
  EXPECT_THAT(refusal(c), HasSubstr("firmware.body_controller | "));
}

TEST(ControllersTest, ARegistrationIsRefusedForATakenOrBadNameOrBadParameters) {
  register_wheel_controller(pi_ff("pi-ff-b"));
  const auto message = [](WheelControllerKind k) {
    try {
      register_wheel_controller(std::move(k));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message(pi_ff("pi-ff-b")), HasSubstr("registered already"));
  EXPECT_THAT(message(pi_ff("pi")), HasSubstr("the built-in one"));
  EXPECT_THAT(message(pi_ff("Bad Name")), HasSubstr("a name must be"));
  WheelControllerKind twice = pi_ff("pi-ff-c");
  twice.parameters.push_back(twice.parameters.front());
  EXPECT_THAT(message(twice), HasSubstr("\"kff\" is given twice"));
  WheelControllerKind outside = pi_ff("pi-ff-d");
  outside.parameters.front().default_value = 30.0;
  EXPECT_THAT(message(outside), HasSubstr("its default 30 is outside [0, 20]"));
  WheelControllerKind none = pi_ff("pi-ff-e");
  none.make = nullptr;
  EXPECT_THAT(message(none), HasSubstr("make() is empty"));
}

TEST(ControllersTest, ParametersMustBeTheChosenControllersAndInTheirRange) {
  register_wheel_controller(pi_ff("pi-ff-f"));
  RobotConfig c;
  c.firmware.controller_params = {{"kff", 1.0}};
  EXPECT_THAT(refusal(c), HasSubstr("firmware.controller_params.kff | "));
  EXPECT_THAT(refusal(c), HasSubstr("they take none"));
  c.firmware.wheel_controller = "pi-ff-f";
  EXPECT_EQ(refusal(c), "accepted");
  c.firmware.controller_params = {{"kff", 25.0}};
  EXPECT_THAT(refusal(c), HasSubstr("firmware.controller_params.kff = 25: must be"));
  c.firmware.controller_params = {{"kf", 1.0}};
  EXPECT_THAT(refusal(c), HasSubstr("they take kff"));
}

// Runs a robot through a few commands; its telemetry and truth as one string of numbers.
std::string trace(const RobotConfig& c) {
  SimRobot robot(c);
  std::string out;
  const SimRobot::Command commands[] = {firmware::make_command(Mode::kWheelSpeeds, 0.0, 10.0, -10.0, 1),
                                        firmware::make_command(Mode::kBodyTwist, 0.3, 0.2, 1.0, 2)};
  for (const SimRobot::Command& command : commands) {
    for (int n = 0; n < 60; ++n) {
      (void)robot.send(command);
      robot.advance_tick();
      for (int i = 0; i < 3; ++i) {
        out += format_value(robot.telemetry().pwm[i]) + " " +
               format_value(robot.telemetry().measured_rad_s[i]) + " ";
      }
      out += format_value(robot.ground_truth().X_WB.x) + " " +
             format_value(robot.ground_truth().X_WB.y) + "\n";
    }
  }
  return out;
}

TEST(ControllersTest, ThePiRegisteredAsOnesOwnRunsTheRobotToTheSameNumbersAndFeedforwardMovesThem) {
  register_wheel_controller(pi_ff("pi-ff-g"));
  RobotConfig builtin;
  RobotConfig own = builtin;
  own.firmware.wheel_controller = "pi-ff-g";
  const std::string expected = trace(builtin);
  EXPECT_EQ(trace(own), expected);
  own.firmware.controller_params = {{"kff", 2.0}};
  EXPECT_NE(trace(own), expected);
}

// Drives straight along body x at speed, whatever the plan says.
struct Straight final : motion::BodyController<double> {
  explicit Straight(double speed_) : speed(speed_) {}
  double speed;
  int resets = 0;
  motion::State2<double> twist(const motion::BodyControlInput<double>&) override {
    return {speed, 0.0, 0.0};
  }
  void reset() override { ++resets; }
};

TEST(ControllersTest, ARegisteredBodyControllerTracksTheRobotsOwnMotionModes) {
  register_body_controller(
      {"straight", "body x at a speed", {{"speed_mps", 0.1, 0.0, 1.0, "m/s", ""}},
       [](const ControllerParams& p, const RobotConfig&) {
         return std::make_shared<Straight>(p.at("speed_mps"));
       }});
  RobotConfig c;
  c.firmware.body_controller = "straight";
  c.firmware.controller_params = {{"speed_mps", 0.2}};
  SimRobot robot(c);
  ASSERT_TRUE(robot.set_pose(0.0, 0.0, 0.0));
  for (int n = 0; n < 200; ++n) {  // a goal along +y: the tracker would go there, this one goes along x
    (void)robot.send(firmware::make_command(Mode::kGoto, 0.0, 1.0, 0.0, 1));
    robot.advance_tick();
  }
  const OmniKinematics kin(c.geometry);
  const Eigen::Vector3d expected = kin.inverse_matrix() * Eigen::Vector3d(0.2, 0.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(robot.telemetry().setpoint_rad_s[i], expected(i), 1e-9) << "wheel " << i;
  }
  EXPECT_GT(robot.ground_truth().X_WB.x, 0.3);  // 3 s at up to 0.2 m/s along x
  EXPECT_LT(std::abs(robot.ground_truth().X_WB.y), 0.1);
}

}  // namespace
}  // namespace omni::plant
