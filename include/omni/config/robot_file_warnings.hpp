#pragma once
// Warnings about a robot file as read, beyond what its numbers alone say (plant::
// plausibility_warnings): what the built-in defaults, which describe the paper's 3 kg robot, put
// into a robot of another size or with another motor, and a motor given by its datasheet that the
// model, with the gearbox friction it was given, cannot spin up to that datasheet's no-load speed.

#include <vector>

#include "omni/config/robot_file.hpp"
#include "omni/plant/robot_warnings.hpp"

namespace omni::config {

/// Of a defaulted size-dependent value, how far from a robot's own it may lie before it is named:
/// a factor of this either way.
inline constexpr double kDefaultMismatchFactor = 2.0;
/// A datasheet motor whose modelled no-load speed falls short of its datasheet's by more than this
/// fraction is named.
inline constexpr double kNoLoadShortfall = 0.1;

/// plant::plausibility_warnings of the configuration, then those of its file: defaulted yaw
/// inertia against m R^2 / 2 of the robot's own mass and base radius; a defaulted collision radius
/// against the robot's own base radius; a defaulted wheel inertia, Coulomb and viscous friction
/// beside a motor of the file's own; a datasheet motor's no-load speed in the model,
/// w0 = (eta K V / R - c) / (eta K^2 / R + b), against the datasheet's.
[[nodiscard]] std::vector<plant::ConfigWarning> robot_file_warnings(const RobotFile& file);

}  // namespace omni::config
