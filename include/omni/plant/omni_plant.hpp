#pragma once
// The physical robot on the floor: a Box2D chassis, three DC gear motors, omni-wheel traction and
// Hall encoders, advanced one physics step at a time from the PWM the firmware last wrote.
//
// One physics step of length h:
//  1. each motor: V = duty V_batt, I = (V - K omega)/R (current-limited; 0 when the bridge coasts at
//     zero duty), tau = eta K I; the wheel
//     spin omega_i is advanced implicitly in its end-of-step value (back-EMF and viscous terms; every
//     impulse below acts on the inertia J + h (eta K^2/R + b));
//  2. impulses: the rollers across each wheel, capped at c_roll N h; then, solved together exactly
//     (one box-constrained LCP, box_lcp.hpp): gearbox Coulomb friction and, on the ground, rolling
//     resistance on each wheel spin, capped at (c + c_rr N r) h (they can stop a wheel, never
//     reverse it), and no slip along each drive direction, coupling wheel spin and chassis, capped
//     at mu N h (the wheel slips beyond);
//  3. the chassis velocity goes to Box2D, world.Step(h) moves it and resolves contacts with walls;
//  4. wheel angles advance by omega_i h and the encoders count;
//  5. each current is taken at the end-of-step wheel speed (the speed the implicit motor torque of
//     step 1 acted at), and the energy adds V I h.
// All impulses are velocity-level, so the result barely depends on h (tested for 0.5 to 2 ms; the
// energy for 0.5 to 7.5 ms).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "omni/core/ground_truth.hpp"
#include "omni/core/se2.hpp"
#include "omni/plant/box_lcp.hpp"
#include "omni/plant/dc_motor.hpp"
#include "omni/plant/hall_encoder.hpp"
#include "omni/plant/robot_config.hpp"

class b2Body;

namespace omni::plant {

class PlantWorld;

/// State and last-step values of one wheel.
struct WheelState {
  double omega_rad_s = 0.0;       ///< spin rate
  double angle_rad = 0.0;         ///< total angle turned since the start
  double voltage_v = 0.0;         ///< motor terminal voltage over the last step
  double current_a = 0.0;         ///< armature current over the last step (at its end-of-step speed)
  double slip_m_s = 0.0;          ///< r omega - ground speed along the drive direction, after the step
  double traction_force_n = 0.0;  ///< floor on chassis along the drive direction, last step
  double roller_force_n = 0.0;    ///< floor on chassis across the wheel (rollers), last step
};

class OmniPlant {
 public:
  /// In a world of its own, with the configuration's arena.
  /// @param config a validated robot configuration; @param instance its resolved instance.
  OmniPlant(const RobotConfig& config, const RobotInstance& instance);
  /// In a world shared with other robots, which must outlive it; the caller sees that the world's
  /// arena is the configuration's (SimWorld does).
  OmniPlant(const RobotConfig& config, const RobotInstance& instance, PlantWorld& world);
  ~OmniPlant();
  OmniPlant(const OmniPlant&) = delete;
  OmniPlant& operator=(const OmniPlant&) = delete;

  /// The PWM counts that hold from now on, per wheel (duty = pwm / pwm_full_scale, clamped to +-1).
  void set_pwm(const std::array<std::int16_t, kNumWheels>& pwm) noexcept;
  /// The duty that holds from now on, per wheel, in [-1, 1] (clamped): what a board's pins give
  /// when it is not a PWM count (an emulated microcontroller's timers). A NaN duty leaves that
  /// wheel's bridge open (disabled): no current, whatever the zero-PWM setting.
  void set_duty(const std::array<double, kNumWheels>& duty) noexcept;
  /// The battery voltage from now on, V.
  void set_battery_voltage(double battery_v) noexcept { battery_v_ = battery_v; }
  /// Scales wheel i's rolling resistance from now on (a patch of floor, a worn wheel).
  void set_rolling_resistance_scale(int wheel, double scale) noexcept;
  /// Fault: wheel i's motor circuit is open from now on (a broken wire): no current, no torque but
  /// its friction, whatever the PWM. false mends it.
  void set_motor_open(int wheel, bool open) noexcept { motor_open_[static_cast<std::size_t>(wheel)] = open; }
  /// Fault: wheel i's encoder counter holds its present value from now on (a dead sensor); false
  /// lets it count again from where the wheel then is, the turns in between lost.
  void set_encoder_stuck(int wheel, bool stuck) noexcept;

  /// Advances one physics step; in a world of its own only (owns_world()).
  void step() noexcept;
  /// A physics step in a shared world, in three parts: begin_step() for every robot in it (motors
  /// and wheel contacts: each chassis's velocity for the step), PlantWorld::step once, then
  /// end_step() for every robot (wall contacts, wheel angles, encoders, energy). step() is the three
  /// for a world of one.
  void begin_step() noexcept;
  void end_step() noexcept;
  [[nodiscard]] bool owns_world() const noexcept { return own_world_ != nullptr; }

  /// Pose X_WB of the body frame (the wheel centre, not the centre of mass).
  [[nodiscard]] Pose2 pose() const noexcept;
  /// Twist of the body frame origin, in the body frame.
  [[nodiscard]] Twist2 twist_B() const noexcept;
  [[nodiscard]] const WheelState& wheel(int i) const noexcept {
    return wheels_[static_cast<std::size_t>(i)];
  }
  /// Encoder counter of wheel i.
  [[nodiscard]] std::int64_t counts(int i) const noexcept {
    const auto w = static_cast<std::size_t>(i);
    return encoder_stuck_[w] ? stuck_counts_[w] : encoders_[w].counts() - encoder_lost_[w];
  }
  /// Where wheel i's first encoder edge sits, in counts, [0, 1): its Hall ring's phase.
  [[nodiscard]] double encoder_phase(int i) const noexcept {
    return encoders_[static_cast<std::size_t>(i)].phase();
  }
  [[nodiscard]] double battery_v() const noexcept { return battery_v_; }
  /// Electrical energy drawn by the three motors since the start, J (sum of V I h; regeneration
  /// counts negative).
  [[nodiscard]] double energy_j() const noexcept { return energy_j_; }
  /// Whether the chassis touched a wall or an obstacle at the end of the last step.
  [[nodiscard]] bool in_contact() const noexcept { return in_contact_; }
  /// Normal impulse of the chassis's contacts with walls and obstacles since the start, N s.
  [[nodiscard]] double contact_impulse_n_s() const noexcept { return contact_impulse_n_s_; }
  /// What only a simulator knows, now, stamped time_us: pose, twist, wheels, energy, contact.
  [[nodiscard]] GroundTruth ground_truth(std::uint64_t time_us) const noexcept;
  /// Steps whose contacts were solved as skidding (a wheel at its traction limit, or a guess of the
  /// stick/turn states that did not settle), and the linear solves those took in all.
  [[nodiscard]] std::int64_t skid_solves() const noexcept { return skid_solves_; }
  [[nodiscard]] std::int64_t lcp_solves() const noexcept { return lcp_solves_; }
  /// Skidding steps whose solve did not converge (none for a valid robot: tests assert it).
  [[nodiscard]] std::int64_t contact_solve_failures() const noexcept { return contact_solve_failures_; }

 private:
  friend class SimWorld;  // a team's world finds its robots' chassis in its contacts
  void solve_contacts(double v[3]) noexcept;
  void solve_contacts_skidding(double v[3], const double w_star[3], const double friction_cap[3],
                               const double j_v[3], unsigned mask_guess,
                               const double lambda_guess[3]) noexcept;
  // What a change of a wheel's step inertia changes: the drive mass matrices, and (through it,
  // update_friction) the friction caps over the step inertia; update_friction alone for the caps.
  void update_drive_mass() noexcept;
  void update_friction() noexcept;

  struct WheelParams {
    DcMotorParams motor;
    double radius_m = 0.0;
    double inertia = 0.0;           // J
    double implicit_inertia = 0.0;  // J + h (eta K^2 / R + b): the inertia an impulse meets
    double step_inertia = 0.0;      // implicit_inertia, or J + h b while the current is fixed
    bool current_limited = false;   // current fixed: at the limit, or open (coasting)
    double normal_n = 0.0;
    double drive[3] = {0, 0, 0};    // chassis Jacobian of the drive direction (dx, dy, q x d)
    double lateral[3] = {0, 0, 0};  // chassis Jacobian across the wheel (nx, ny, q x n)
    double lateral_mass_inv = 0.0;  // L M^-1 L^T
    // What a step uses that changes only with the parameters above, kept as each step would compute
    // it, so that a step computes it the same to the bit:
    double drive_gain_h = 0.0;  // h eta K / R: the drive impulse of a volt for one step
    double roller_cap = 0.0;    // c_roll N h: the rollers' largest impulse
    double roller_sure = 0.0;   // a slide beyond this meets roller_cap however its quotient rounds
    double traction_cap = 0.0;  // mu N h: the largest drive impulse before the wheel skids
    double friction_cap = 0.0;  // (c + c_rr s N r) h: the dry friction inside the wheel (update_friction)
    double friction_dw = 0.0;   // friction_cap / step_inertia
  };

  double h_;
  double battery_v_;
  double drop_v_;
  double pwm_full_scale_;
  double coulomb_nm_;
  double viscous_nm_s_;
  double mu_;
  double rolling_resistance_;
  double roller_resistance_;
  bool lifted_;
  bool coast_at_zero_pwm_;
  double mass_inv_;
  double inertia_inv_;
  std::array<double, 2> com_B_;
  std::array<WheelParams, kNumWheels> params_;
  std::array<double, kNumWheels> rolling_scale_{1.0, 1.0, 1.0};
  std::array<bool, kNumWheels> motor_open_{false, false, false};
  std::array<bool, kNumWheels> bridge_open_{false, false, false};  // set_duty's NaN
  std::array<bool, kNumWheels> encoder_stuck_{false, false, false};
  std::array<std::int64_t, kNumWheels> stuck_counts_{0, 0, 0};   // held while stuck
  std::array<std::int64_t, kNumWheels> encoder_lost_{0, 0, 0};   // counts missed while stuck
  double drive_mass_diag_[3] = {};    // A_ii, for the capped iterations
  double drive_mass_[3][3] = {};      // A
  double drive_mass_inv_by_mask_[8][3][3] = {};  // A^-1 with the held wheels of each mask
  unsigned stick_mask_ = 0;           // wheels held by their friction in the last step
  std::int64_t skid_solves_ = 0;
  std::int64_t lcp_solves_ = 0;
  std::int64_t contact_solve_failures_ = 0;
  std::array<double, kNumWheels> duty_{0.0, 0.0, 0.0};
  std::array<WheelState, kNumWheels> wheels_;
  std::vector<HallEncoder> encoders_;
  double energy_j_ = 0.0;
  bool in_contact_ = false;
  int touching_ = 0;  // the chassis's contacts touching now, kept by its world (PlantWorld)
  double contact_impulse_n_s_ = 0.0;
  OmniPlant(const RobotConfig& config, const RobotInstance& instance, PlantWorld* shared);
  std::unique_ptr<PlantWorld> own_world_;  // null in a shared world
  PlantWorld* world_ = nullptr;
  b2Body* chassis_ = nullptr;
};

}  // namespace omni::plant
