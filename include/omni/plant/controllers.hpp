#pragma once
// The controllers a simulated robot's firmware can run, by name: the built-in velocity PI ("pi")
// and tracker ("track"), and the user's own, registered by the user's program before it runs
// anything (docs/own-controller.md). A robot file chooses them (firmware.wheel_controller,
// firmware.body_controller) and gives their parameters (firmware.controller_params); the robot on
// record names them, so a run says which controller ran.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "omni/firmware/wheel_controller.hpp"
#include "omni/motion/body_controller.hpp"

namespace omni::plant {

struct RobotConfig;

/// The names of the built-in controllers.
inline constexpr const char* kBuiltInWheelController = "pi";
inline constexpr const char* kBuiltInBodyController = "track";

/// A parameter a controller takes from firmware.controller_params: its key, default and range.
struct ControllerParameter {
  std::string key;         ///< [a-z][a-z0-9_]*
  double default_value;    ///< used when the robot file leaves it out
  double lo;               ///< allowed range [lo, hi]
  double hi;
  std::string unit;
  std::string doc;
};

/// firmware.controller_params with every parameter of the chosen controllers, defaults filled in.
using ControllerParams = std::map<std::string, double>;

/// A wheel-speed controller of one's own. make() is called once per simulated robot, from any
/// thread (sweeps run robots on several), with the robot's parameters and its configuration.
struct WheelControllerKind {
  std::string name;  ///< [a-z][a-z0-9_-]*, not "pi"
  std::string doc;   ///< one line
  std::vector<ControllerParameter> parameters;
  std::function<std::shared_ptr<firmware::WheelController<double>>(const ControllerParams&,
                                                                    const RobotConfig&)>
      make;
};

/// A body controller of one's own (the motion modes' tracker), as WheelControllerKind.
struct BodyControllerKind {
  std::string name;  ///< [a-z][a-z0-9_-]*, not "track"
  std::string doc;
  std::vector<ControllerParameter> parameters;
  std::function<std::shared_ptr<motion::BodyController<double>>(const ControllerParams&,
                                                                const RobotConfig&)>
      make;
};

/// Registers a controller for every robot made after it. @throws std::invalid_argument for a
/// name already taken or not of the form above, a parameter key twice or badly formed, a default
/// outside its range, or no make().
void register_wheel_controller(WheelControllerKind kind);
void register_body_controller(BodyControllerKind kind);

/// The registered names, built-in first.
[[nodiscard]] std::vector<std::string> wheel_controller_names();
[[nodiscard]] std::vector<std::string> body_controller_names();

/// The controllers a robot runs, made from its firmware settings; null for a built-in one.
struct MadeControllers {
  std::shared_ptr<firmware::WheelController<double>> wheels;
  std::shared_ptr<motion::BodyController<double>> body;
};

/// Checks the robot's choice: both names registered, every key of controller_params a parameter
/// of one of them and in its range. @throws omni::ConfigError naming firmware.wheel_controller,
/// firmware.body_controller or firmware.controller_params.<key>.
void check_controllers(const RobotConfig& config);

/// Makes the robot's controllers (after check_controllers()).
[[nodiscard]] MadeControllers make_controllers(const RobotConfig& config);

/// Whether the robot runs the built-in controllers only.
[[nodiscard]] bool uses_built_in_controllers(const RobotConfig& config);

}  // namespace omni::plant
