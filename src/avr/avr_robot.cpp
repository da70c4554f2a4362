#include "omni/avr/avr_robot.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <numbers>

#include "mega2560.hpp"
#include "omni/core/checks.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/plant/controllers.hpp"

namespace omni::avr {
namespace {

// Float constants in robot.hpp against the host's doubles: a relative tolerance of a few float ulps.
constexpr double kFloatTol = 1e-5;

bool near(double a, double b) { return std::abs(a - b) <= kFloatTol * std::max(1.0, std::abs(b)); }

// sizeof(FirmwareConfig<float>) under avr-gcc (byte-aligned): six floats, a bool and an int16
// (27 bytes), the twist map (36: 63), the odometry map (36: 99), the FollowerConfig's nine floats
// (36: 135), the kicker's recharge time (4: 139).
constexpr std::size_t kConfigBytes = 6 * 4 + 1 + 2 + 9 * 4 + 9 * 4 + 9 * 4 + 4;

}  // namespace

std::vector<std::string> sketch_differences(const plant::RobotConfig& config,
                                            const firmware::FirmwareConfig<float>& sketch) {
  std::vector<std::string> out;
  const auto differ = [&out](const std::string& field, double file, double compiled) {
    out.push_back(field + " " + format_value(file) + " (the sketch's: " + format_value(compiled) + ")");
  };
  if (!near(config.counts_per_rev(), sketch.counts_per_rev)) {
    differ("encoder counts per wheel turn", config.counts_per_rev(), sketch.counts_per_rev);
  }
  if (config.firmware.pwm_limit != sketch.pwm_limit) {
    differ("firmware.pwm_limit", config.firmware.pwm_limit, sketch.pwm_limit);
  }
  if (config.firmware.cut_at_zero_setpoint != sketch.cut_at_zero_setpoint) {
    differ("firmware.cut_at_zero_setpoint", config.firmware.cut_at_zero_setpoint ? 1 : 0,
           sketch.cut_at_zero_setpoint ? 1 : 0);
  }
  if (!near(config.firmware.command_timeout_s, sketch.command_timeout_s)) {
    differ("firmware.command_timeout_s", config.firmware.command_timeout_s, sketch.command_timeout_s);
  }
  if (const double recharge = config.kicker ? config.kicker->recharge_s : 0.0;
      !near(recharge, sketch.kick_recharge_s)) {
    differ("kicker.recharge_s", recharge, sketch.kick_recharge_s);
  }
  if (!near(config.firmware.max_wheel_speed_rad_s, sketch.max_wheel_speed_rad_s)) {
    differ("firmware.max_wheel_speed_rad_s", config.firmware.max_wheel_speed_rad_s,
           sketch.max_wheel_speed_rad_s);
  }
  const OmniKinematics nominal(config.geometry);
  bool geometry_differs = false;
  for (int i = 0; i < 3 && !geometry_differs; ++i) {
    for (int j = 0; j < 3 && !geometry_differs; ++j) {
      const double file = nominal.inverse_matrix()(i, j);
      const double compiled = sketch.twist_map.m[i][j];
      if (!near(compiled, file)) {
        differ("the twist map from geometry (row " + std::to_string(i) + ", column " +
                   std::to_string(j) + ")",
               file, compiled);
        geometry_differs = true;  // one entry says it: the geometry differs
      }
    }
  }
  // The odometry map against the forward matrix (m per rad) times the radians of a count, within
  // kFloatTol of the matrix's largest entry (its entries are 1e-4 m per count, one of them 0).
  const double radians_per_count = 2.0 * std::numbers::pi / config.counts_per_rev();
  const double scale = nominal.forward_matrix().cwiseAbs().maxCoeff() * radians_per_count;
  bool odometry_differs = geometry_differs;  // the twist map's entry has said it
  for (int i = 0; i < 3 && !odometry_differs; ++i) {
    for (int j = 0; j < 3 && !odometry_differs; ++j) {
      const double file = nominal.forward_matrix()(i, j) * radians_per_count;
      const double compiled = sketch.odometry_map.m[i][j];
      if (std::abs(compiled - file) > kFloatTol * scale) {
        differ("the odometry map from geometry and counts (row " + std::to_string(i) + ", column " +
                   std::to_string(j) + ")",
               file, compiled);
        odometry_differs = true;  // one entry says it, as for the twist map
      }
    }
  }
  // The motion settings: the limits the sketch holds are (1 - margin) x the file's top values;
  // each is named by the file's key, with the value the sketch's limit stands for.
  const motion::Settings& m = config.motion;
  const double keep = 1.0 - m.margin;
  const motion::FollowerConfig<float>& f = sketch.motion;
  if (firmware::motion_off(f)) {
    out.push_back("motion: the sketch's motion settings are all zero (motion modes off), the robot "
                  "file's are not");
    return out;
  }
  const auto top = [&](const std::string& field, double file_top, double compiled_limit) {
    if (!near(compiled_limit, keep * file_top)) {
      out.push_back(field + " " + format_value(file_top) + " x (1 - motion.margin " +
                    format_value(m.margin) + ") = " + format_value(keep * file_top) +
                    " (the sketch's limit: " + format_value(compiled_limit) + ")");
    }
  };
  top("motion.top_speed_mps", m.top_speed_mps, f.limits.v_max);
  top("motion.top_acceleration_mps2", m.top_acceleration_mps2, f.limits.a_max);
  top("motion.top_turn_rate_rad_s", m.top_turn_rate_rad_s, f.limits.omega_max);
  top("motion.top_angular_acceleration_rad_s2", m.top_angular_acceleration_rad_s2,
      f.limits.alpha_max);
  if (!near(m.k_position_per_s, f.gains.k_position)) {
    differ("motion.k_position_per_s", m.k_position_per_s, f.gains.k_position);
  }
  if (!near(m.k_heading_per_s, f.gains.k_heading)) {
    differ("motion.k_heading_per_s", m.k_heading_per_s, f.gains.k_heading);
  }
  if (!near(m.lead_s, f.lead_s)) {
    differ("motion.lead_s", m.lead_s, f.lead_s);
  }
  if (!near(m.replan_threshold_m, f.replan_threshold_m)) {
    differ("motion.replan_threshold_m", m.replan_threshold_m, f.replan_threshold_m);
  }
  return out;
}

std::optional<firmware::FirmwareConfig<float>> read_firmware_config(const AvrBoard& board) {
  const std::uint32_t pointer = board.symbol("_ZN12_GLOBAL__N_16g_coreE");
  if (pointer == 0) {
    return std::nullopt;
  }
  const std::vector<std::uint8_t> p = board.read_data(pointer, 2);
  const auto core = static_cast<std::uint32_t>(p[0] | (p[1] << 8));
  if (core == 0) {
    return std::nullopt;
  }
  // FirmwareConfig<float> as avr-gcc lays it out: byte-aligned, little-endian.
  // 63 bytes up to the twist map, then the odometry map (36) and the motion settings (9 x 4).
  const std::vector<std::uint8_t> b = board.read_data(core, kConfigBytes);
  std::size_t at = 0;
  const auto f32 = [&b, &at] {
    float v = 0.0f;
    std::memcpy(&v, &b[at], 4);
    at += 4;
    return v;
  };
  firmware::FirmwareConfig<float> c;
  c.period_s = f32();
  c.kp = f32();
  c.ki = f32();
  c.cut_at_zero_setpoint = b[at++] != 0;
  c.pwm_limit = static_cast<std::int16_t>(b[at] | (b[at + 1] << 8));
  at += 2;
  c.counts_per_rev = f32();
  c.command_timeout_s = f32();
  c.max_wheel_speed_rad_s = f32();
  for (auto& row : c.twist_map.m) {
    for (float& v : row) {
      v = f32();
    }
  }
  for (auto& row : c.odometry_map.m) {
    for (float& v : row) {
      v = f32();
    }
  }
  c.motion.limits.v_max = f32();
  c.motion.limits.a_max = f32();
  c.motion.limits.omega_max = f32();
  c.motion.limits.alpha_max = f32();
  c.motion.gains.k_position = f32();
  c.motion.gains.k_heading = f32();
  c.motion.lead_s = f32();
  c.motion.replan_threshold_m = f32();
  c.motion.period_s = f32();
  c.kick_recharge_s = f32();
  return c;
}

namespace {

// Physics steps the board may take to run setup() (0.4 ms for the shipped sketch).
constexpr int kBootSteps = 200;

plant::RobotConfig checked(const plant::RobotConfig& config) {
  plant::validate(config);
  const double cycles = config.sim.physics_dt_s * mega2560::kClockHz;
  if (std::abs(cycles - std::round(cycles)) > 1e-6) {
    refuse("sim.physics_dt_s", config.sim.physics_dt_s,
           "must be a whole number of the board's 16 MHz cycles");
  }
  if (config.firmware.wheel_controller != plant::kBuiltInWheelController) {
    refuse("firmware.wheel_controller",
           "must be pi on the emulated board: the sketch's ELF runs the controllers compiled into "
           "it, not '" + config.firmware.wheel_controller + "' of this program");
  }
  if (config.firmware.body_controller != plant::kBuiltInBodyController) {
    refuse("firmware.body_controller",
           "must be track on the emulated board: the sketch's ELF runs the controllers compiled "
           "into it, not '" + config.firmware.body_controller + "' of this program");
  }
  if (config.encoder.quadrature) {
    refuse("encoder.quadrature", "must be false on the emulated board: the sketch's wiring "
                                 "(pins.hpp) has one Hall channel a motor");
  }
  if (config.encoder.missed_edge_probability > 0.0 || config.encoder.spurious_edge_probability > 0.0) {
    refuse("encoder.missed_edge_probability",
           "must be 0 (and encoder.spurious_edge_probability too) on the emulated board: it sees "
           "the sensor's edges, not a counter the plant can miscount");
  }
  return config;
}

}  // namespace

AvrRobot::AvrRobot(const plant::RobotConfig& config, const std::string& elf_path, Wiring wiring)
    : config_(checked(config)),
      plant_(std::make_unique<plant::OmniPlant>(config_, plant::resolve_instance(config_))),
      board_(std::make_unique<AvrBoard>(elf_path, wiring)),
      cycles_per_step_(static_cast<std::uint64_t>(std::llround(config_.sim.physics_dt_s * mega2560::kClockHz))),
      dt_us_(static_cast<std::uint64_t>(std::llround(config_.sim.physics_dt_s * 1e6))),
      counts_per_rad_(config_.counts_per_rev() / (2.0 * std::numbers::pi)) {
  set_battery_v(config_.sim.battery_v);
  for (std::size_t w = 0; w < 3; ++w) {
    hall_x_[w] = plant_->wheel(static_cast<int>(w)).angle_rad * counts_per_rad_ +
                 plant_->encoder_phase(static_cast<int>(w));
    const double frac = hall_x_[w] - std::floor(hall_x_[w]);
    board_->set_encoder_level(static_cast<int>(w), frac < 0.5);
  }
  // Boot: the sketch's setup() builds its firmware core; then the robot file must describe it.
  const bool readable = board_->symbol("_ZN12_GLOBAL__N_16g_coreE") != 0;
  for (int k = 0; k < kBootSteps && readable && !firmware_config_; ++k) {
    if (!step()) {
      throw std::invalid_argument(elf_path + ": the firmware stopped while booting on the emulated board");
    }
    firmware_config_ = read_firmware_config(*board_);
  }
  if (firmware_config_) {
    const std::vector<std::string> differences = sketch_differences(config_, *firmware_config_);
    if (!differences.empty()) {
      std::string text = "the robot file's firmware is not the one the sketch " + elf_path + " runs:";
      for (const std::string& d : differences) {
        text += " " + d + ";";
      }
      text += " build the sketch for this robot (scripts/build-sketch.sh ROBOT.yaml DIR writes its "
              "robot.hpp from the robot file), or give the robot file it was built for";
      refuse("firmware", text);
    }
  }
}

AvrRobot::~AvrRobot() = default;

std::uint64_t AvrRobot::time_us() const noexcept { return static_cast<std::uint64_t>(steps_) * dt_us_; }

void AvrRobot::set_battery_v(double battery_v) {
  plant_->set_battery_voltage(battery_v);
  board_->set_battery_v(battery_v);
}

void AvrRobot::set_encoder_stuck(int wheel, bool stuck) {
  stuck_[static_cast<std::size_t>(wheel)] = stuck;
}

// The Hall level is high while the fractional count is below one half: a rising edge at each whole
// count going forward and at each half count going back, as one channel of a magnet ring shows.
// The transitions of the path from hall_x_ to x_to, linear in time over [from, to).
void AvrRobot::schedule_edges(std::size_t w, double x_to, std::uint64_t from, std::uint64_t to) {
  const double x_from = hall_x_[w];
  hall_x_[w] = x_to;
  if (stuck_[w] || x_to == x_from) {
    return;
  }
  const auto n_from = static_cast<std::int64_t>(std::floor(2.0 * x_from));
  const auto n_to = static_cast<std::int64_t>(std::floor(2.0 * x_to));
  const double span = static_cast<double>(to - from);
  const auto at = [&](double crossing) {
    const double f = (crossing - x_from) / (x_to - x_from);
    return from + static_cast<std::uint64_t>(std::clamp(f, 0.0, 1.0) * span);
  };
  for (std::int64_t j = n_from + 1; j <= n_to; ++j) {  // forward across j / 2
    board_->schedule_encoder(static_cast<int>(w), j % 2 == 0, at(0.5 * static_cast<double>(j)));
  }
  for (std::int64_t j = n_from; j > n_to; --j) {  // back across j / 2
    board_->schedule_encoder(static_cast<int>(w), (j - 1) % 2 == 0, at(0.5 * static_cast<double>(j)));
  }
}

bool AvrRobot::step() {
  if (crashed_) {
    return false;
  }
  const std::uint64_t from = static_cast<std::uint64_t>(steps_) * cycles_per_step_;
  const std::uint64_t to = from + cycles_per_step_;
  const double h = config_.sim.physics_dt_s;
  for (std::size_t w = 0; w < 3; ++w) {
    const plant::WheelState& s = plant_->wheel(static_cast<int>(w));
    const double x_now = s.angle_rad * counts_per_rad_ + plant_->encoder_phase(static_cast<int>(w));
    // The path so far ends where the last prediction did; this step's goes on to the present
    // angle carried forward one step: it absorbs the last step's prediction error.
    schedule_edges(w, x_now + s.omega_rad_s * h * counts_per_rad_, from, to);
  }
  if (!board_->run_until(to)) {
    crashed_ = true;
    return false;
  }
  plant_->set_duty(board_->take_duty());
  plant_->step();
  ++steps_;
  return true;
}

}  // namespace omni::avr
