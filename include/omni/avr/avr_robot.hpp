#pragma once
// The sketch's own binary on an emulated Mega 2560 (AvrBoard) joined to the simulated floor robot
// (OmniPlant): firmware-in-the-loop. One physics step of length h is 16 MHz x h cycles of the
// board: the board runs them with the encoders' Hall edges at the cycle each happens, and the
// bridge inputs' duty over those same cycles drives the motors for the step. The edges come from
// the wheel angle predicted over the step from its spin at the start (the plant steps after the
// board); the path of the predicted angle starts each step where the last one ended, so every edge
// of the true angle is raised once, at most one step's prediction error late or early (a fraction
// of a count). Deterministic: the same ELF, configuration and seed give the same run, bit for bit.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/avr/avr_board.hpp"
#include "omni/core/ground_truth.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/plant/omni_plant.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::avr {

/// Where the robot file's firmware differs from the one the sketch runs (its robot.hpp, compiled in:
/// counts per turn, the twist map from the nominal geometry, the odometry map from it and the
/// counts, the PWM limit, the zero-setpoint cut, the watchdog, the wheel-speed limit, and the
/// motion: section's limits ((1 - margin) x each top value, named by the top value's key), gains,
/// lead and replanning threshold), each naming the field and both values; one entry for each
/// matrix, and one for a sketch whose motion settings are all zero (motion modes off). The period
/// and the wheels' gains are not among them (nor the motion settings' period, which follows it):
/// the bench sets those over the serial link, as on the real robot.
[[nodiscard]] std::vector<std::string> sketch_differences(const plant::RobotConfig& config,
                                                          const firmware::FirmwareConfig<float>& sketch);

/// The firmware configuration a sketch runs, read from the board's data space: the FirmwareCore the
/// sketch's `g_core` points to (omni_firmware.ino keeps it so, in an anonymous namespace), whose first
/// member is its configuration, laid out as avr-gcc lays it (no padding: 135 bytes). Empty when the ELF has no
/// `g_core` or it is still null (before setup()).
[[nodiscard]] std::optional<firmware::FirmwareConfig<float>> read_firmware_config(const AvrBoard& board);

class AvrRobot {
 public:
  /// Loads the ELF, builds the plant from the configuration (validated) and boots the board through
  /// the sketch's setup() (the first steps of the run), then checks the firmware it runs.
  /// @throws omni::ConfigError when the configuration cannot run on the sketch (sketch_differences
  /// against the configuration read from the board, a physics step that is not a whole number of
  /// cycles, a quadrature or faulty encoder the board's single Hall channel cannot show);
  /// std::invalid_argument naming the ELF when it cannot load or crashes while booting.
  AvrRobot(const plant::RobotConfig& config, const std::string& elf_path, Wiring wiring = {});
  ~AvrRobot();
  AvrRobot(const AvrRobot&) = delete;
  AvrRobot& operator=(const AvrRobot&) = delete;

  /// Advances one physics step (board first, then the plant). False, changing nothing more, once
  /// the firmware has crashed.
  bool step();

  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  [[nodiscard]] std::uint64_t time_us() const noexcept;
  [[nodiscard]] GroundTruth ground_truth() const noexcept { return plant_->ground_truth(time_us()); }

  /// The battery from now on: the plant's supply and the voltage on the board's battery pin.
  void set_battery_v(double battery_v);
  /// Fault: wheel i's Hall sensor holds its level from now on (a dead sensor); false lets it follow
  /// the wheel again, the edges in between lost.
  void set_encoder_stuck(int wheel, bool stuck);

  [[nodiscard]] AvrBoard& board() noexcept { return *board_; }
  [[nodiscard]] const AvrBoard& board() const noexcept { return *board_; }
  [[nodiscard]] plant::OmniPlant& plant() noexcept { return *plant_; }
  [[nodiscard]] const plant::RobotConfig& config() const noexcept { return config_; }
  /// What read_firmware_config found after setup(): empty when the ELF's firmware cannot be read,
  /// and the robot file's firmware settings could not be checked.
  [[nodiscard]] const std::optional<firmware::FirmwareConfig<float>>& firmware_config() const noexcept {
    return firmware_config_;
  }

 private:
  void schedule_edges(std::size_t wheel, double x_to, std::uint64_t from, std::uint64_t to);

  plant::RobotConfig config_;
  std::unique_ptr<plant::OmniPlant> plant_;
  std::unique_ptr<AvrBoard> board_;
  std::uint64_t cycles_per_step_ = 0;
  std::uint64_t dt_us_ = 0;
  double counts_per_rad_ = 0.0;
  std::int64_t steps_ = 0;
  bool crashed_ = false;
  std::array<double, 3> hall_x_{};  // the predicted path's position, counts + phase
  std::array<bool, 3> stuck_{};
  std::optional<firmware::FirmwareConfig<float>> firmware_config_;
};

}  // namespace omni::avr
