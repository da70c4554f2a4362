#pragma once
// Private to omni::plant: the firmware configuration built from a RobotConfig, and the firmware's
// own validation turned into ConfigError.

#include <string>

#include "omni/core/kinematics.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {

/// The HAL-independent firmware configuration for a robot (the twist map from its nominal geometry).
firmware::FirmwareConfig<double> make_firmware_config(const RobotConfig& config,
                                                      const OmniKinematics& nominal);

/// A firmware rule in words: "must be finite and in [0.0005, 1] s", or a kOther rule's note.
std::string allowed_by(const firmware::FieldRule& rule);

/// Runs the firmware's check() and throws ConfigError naming the field and its value on failure.
void check_firmware_config(const firmware::FirmwareConfig<double>& fw,
                           const FirmwareSettings& settings);

}  // namespace omni::plant
