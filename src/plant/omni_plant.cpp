#include "omni/plant/omni_plant.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <box2d/box2d.h>

#include "omni/core/random.hpp"
#include "omni/plant/box_lcp.hpp"
#include "omni/plant/plant_world.hpp"

namespace omni::plant {
namespace {

constexpr int kMaxActiveSetRounds = 6;    // stick/turn guesses before falling back to the sweeps
constexpr std::int16_t kRobotGroup = -1;  // Box2D: a negative group never collides with itself

double sign(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

OmniPlant::OmniPlant(const RobotConfig& config, const RobotInstance& instance)
    : OmniPlant(config, instance, nullptr) {}

OmniPlant::OmniPlant(const RobotConfig& config, const RobotInstance& instance, PlantWorld& world)
    : OmniPlant(config, instance, &world) {}

OmniPlant::OmniPlant(const RobotConfig& config, const RobotInstance& instance, PlantWorld* shared)
    : h_(config.sim.physics_dt_s),
      battery_v_(config.sim.battery_v),
      drop_v_(config.motor.driver_drop_v),
      pwm_full_scale_(config.motor.pwm_full_scale),
      coulomb_nm_(config.motor.coulomb_friction_nm),
      viscous_nm_s_(config.motor.viscous_friction_nm_s),
      mu_(config.traction.mu),
      rolling_resistance_(config.traction.rolling_resistance),
      roller_resistance_(config.traction.roller_resistance),
      lifted_(config.sim.lifted),
      coast_at_zero_pwm_(config.motor.zero_pwm == ZeroPwm::kCoast),
      mass_inv_(1.0 / config.chassis.mass_kg),
      inertia_inv_(1.0 / config.chassis.yaw_inertia_kg_m2),
      com_B_(config.chassis.com_offset_m) {
  const OmniGeometry& g = instance.geometry;
  for (int i = 0; i < kNumWheels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    WheelParams& w = params_[k];
    w.motor.torque_constant = instance.torque_constant[k];
    w.motor.resistance_ohm = instance.resistance_ohm[k];
    w.motor.efficiency = config.motor.efficiency;
    w.motor.current_limit_a = config.motor.current_limit_a;
    w.radius_m = g.radius_of(i);
    w.inertia = config.motor.wheel_inertia_kg_m2;
    w.normal_n = instance.normal_load_n[k];
    const double alpha = g.wheel_angles_rad[k];
    const double drive_angle = alpha + g.mount_offsets_rad[k];
    const double qx = g.base_radius_m * std::cos(alpha) - com_B_[0];
    const double qy = g.base_radius_m * std::sin(alpha) - com_B_[1];
    const double dx = -std::sin(drive_angle);
    const double dy = std::cos(drive_angle);
    const double nx = std::cos(drive_angle);
    const double ny = std::sin(drive_angle);
    w.drive[0] = dx;
    w.drive[1] = dy;
    w.drive[2] = qx * dy - qy * dx;
    w.lateral[0] = nx;
    w.lateral[1] = ny;
    w.lateral[2] = qx * ny - qy * nx;
    w.lateral_mass_inv = (nx * nx + ny * ny) * mass_inv_ + w.lateral[2] * w.lateral[2] * inertia_inv_;
  }
  for (WheelParams& w : params_) {
    const double k = w.motor.torque_constant;
    w.implicit_inertia =
        w.inertia + h_ * (w.motor.efficiency * k * k / w.motor.resistance_ohm + viscous_nm_s_);
    w.step_inertia = w.implicit_inertia;
    w.drive_gain_h = h_ * (w.motor.efficiency * k / w.motor.resistance_ohm);
    w.roller_cap = roller_resistance_ * w.normal_n * h_;
    // The roller impulse is clamp(-slide / L M^-1 L^T, -cap, cap). Where |slide| is over
    // cap L M^-1 L^T by a relative 1e-9, the exact quotient is beyond the cap by as much, and its
    // rounding (a relative 1.1e-16, the product's here likewise) cannot bring it back: the clamp
    // gives the cap, and the step need not wait for the division.
    w.roller_sure = w.roller_cap * w.lateral_mass_inv * (1.0 + 1e-9);
    w.traction_cap = mu_ * w.normal_n * h_;
  }
  update_drive_mass();

  encoders_.reserve(kNumWheels);
  for (int i = 0; i < kNumWheels; ++i) {
    std::mt19937_64 rng = make_rng(config.sim.seed, RandomStream::kEncoder, static_cast<std::uint64_t>(i));
    const double phase = uniform01(rng);
    encoders_.emplace_back(config.counts_per_rev(), phase, config.encoder.missed_edge_probability,
                           config.encoder.spurious_edge_probability, rng());
  }

  // A world of its own: the chassis first, then the arena, the order Box2D has always been given
  // here (its contacts are created in that order). A shared world has its arena already.
  if (shared == nullptr) {
    own_world_.reset(new PlantWorld());
  }
  world_ = shared != nullptr ? shared : own_world_.get();
  b2BodyDef def;
  def.type = lifted_ ? b2_staticBody : b2_dynamicBody;
  def.allowSleep = false;
  def.position.Set(static_cast<float>(config.sim.start_pose.x),
                   static_cast<float>(config.sim.start_pose.y));
  def.angle = static_cast<float>(config.sim.start_pose.theta);
  chassis_ = world_->world_->CreateBody(&def);
  if (lifted_) {
    world_->count_toi_body(1);
  }
  b2CircleShape hull;
  hull.m_radius = static_cast<float>(config.chassis.collision_radius_m);
  b2FixtureDef fixture;
  fixture.shape = &hull;
  fixture.density = 0.0f;
  fixture.friction = 0.3f;
  // Robots sharing a world never collide, but for a team's (0: Box2D's default, everything collides).
  fixture.filter.groupIndex = world_->robots_collide_ ? std::int16_t{0} : kRobotGroup;
  fixture.userData.pointer = reinterpret_cast<std::uintptr_t>(&touching_);
  chassis_->CreateFixture(&fixture);
  if (!lifted_) {
    b2MassData mass;
    mass.mass = static_cast<float>(config.chassis.mass_kg);
    mass.center.Set(static_cast<float>(com_B_[0]), static_cast<float>(com_B_[1]));
    // Box2D takes the inertia about the body origin.
    mass.I = static_cast<float>(config.chassis.yaw_inertia_kg_m2 +
                                config.chassis.mass_kg *
                                    (com_B_[0] * com_B_[0] + com_B_[1] * com_B_[1]));
    chassis_->SetMassData(&mass);
  }
  if (shared == nullptr) {
    own_world_->add_arena(config.arena);
  }
  ++world_->robots_;
}

OmniPlant::~OmniPlant() {
  if (own_world_ == nullptr) {  // a shared world goes on without it
    world_->world_->DestroyBody(chassis_);
    if (lifted_) {
      world_->count_toi_body(-1);
    }
  }
  --world_->robots_;
}

void OmniPlant::update_friction() noexcept {
  for (std::size_t k = 0; k < params_.size(); ++k) {
    WheelParams& p = params_[k];
    p.friction_cap =
        (coulomb_nm_ + rolling_resistance_ * rolling_scale_[k] * p.normal_n * p.radius_m) * h_;
    p.friction_dw = p.friction_cap / p.step_inertia;
  }
}

void OmniPlant::update_drive_mass() noexcept {
  // A_ij = delta_ij r_i^2 / J'_i + J_i M^-1 J_j^T with J'_i the wheel's step inertia; constant in
  // the body frame while no motor changes between current-limited and not.
  Eigen::Matrix3d a;
  for (int i = 0; i < kNumWheels; ++i) {
    const WheelParams& wi = params_[static_cast<std::size_t>(i)];
    for (int j = 0; j < kNumWheels; ++j) {
      const WheelParams& wj = params_[static_cast<std::size_t>(j)];
      a(i, j) = (wi.drive[0] * wj.drive[0] + wi.drive[1] * wj.drive[1]) * mass_inv_ +
                wi.drive[2] * wj.drive[2] * inertia_inv_;
    }
    a(i, i) += wi.radius_m * wi.radius_m / wi.step_inertia;
  }
  for (int i = 0; i < kNumWheels; ++i) {
    drive_mass_diag_[i] = a(i, i);
    for (int j = 0; j < kNumWheels; ++j) {
      drive_mass_[i][j] = a(i, j);
    }
  }
  // A wheel held by its friction does not turn: its r^2 / J' term drops out. Mask 0 (no wheel held)
  // is A^-1 itself.
  for (unsigned mask = 0; mask < 8U; ++mask) {
    Eigen::Matrix3d held = a;
    for (int i = 0; i < kNumWheels; ++i) {
      if ((mask >> i) & 1U) {
        const WheelParams& w = params_[static_cast<std::size_t>(i)];
        held(i, i) -= w.radius_m * w.radius_m / w.step_inertia;
      }
    }
    const Eigen::Matrix3d inv = held.inverse();
    for (int i = 0; i < kNumWheels; ++i) {
      for (int j = 0; j < kNumWheels; ++j) {
        drive_mass_inv_by_mask_[mask][i][j] =
            inv(i, j);
      }
    }
  }
  update_friction();  // friction_dw is over the step inertia too
}

GroundTruth OmniPlant::ground_truth(std::uint64_t time_us) const noexcept {
  GroundTruth truth;
  truth.time_us = time_us;
  truth.X_WB = pose();
  truth.twist_B = twist_B();
  for (int i = 0; i < kNumWheels; ++i) {
    const WheelState& w = wheel(i);
    const auto k = static_cast<std::size_t>(i);
    truth.wheel_speed_rad_s[k] = w.omega_rad_s;
    truth.slip_m_s[k] = w.slip_m_s;
    truth.current_a[k] = w.current_a;
    truth.voltage_v[k] = w.voltage_v;
  }
  truth.energy_j = energy_j_;
  truth.contact = in_contact_;
  truth.contact_impulse_n_s = contact_impulse_n_s_;
  return truth;
}

void OmniPlant::set_pwm(const std::array<std::int16_t, kNumWheels>& pwm) noexcept {
  for (std::size_t i = 0; i < pwm.size(); ++i) {
    bridge_open_[i] = false;
    duty_[i] = std::clamp(static_cast<double>(pwm[i]) / pwm_full_scale_, -1.0, 1.0);
  }
}

void OmniPlant::set_duty(const std::array<double, kNumWheels>& duty) noexcept {
  for (std::size_t i = 0; i < duty.size(); ++i) {
    bridge_open_[i] = std::isnan(duty[i]);
    duty_[i] = bridge_open_[i] ? 0.0 : std::clamp(duty[i], -1.0, 1.0);
  }
}

void OmniPlant::set_rolling_resistance_scale(int wheel, double scale) noexcept {
  if (wheel >= 0 && wheel < kNumWheels && std::isfinite(scale) && scale >= 0.0) {
    rolling_scale_[static_cast<std::size_t>(wheel)] = scale;
    update_friction();
  }
}

void OmniPlant::set_encoder_stuck(int wheel, bool stuck) noexcept {
  const auto w = static_cast<std::size_t>(wheel);
  if (stuck == encoder_stuck_[w]) {
    return;
  }
  if (stuck) {
    stuck_counts_[w] = counts(wheel);
  } else {
    encoder_lost_[w] = encoders_[w].counts() - stuck_counts_[w];
  }
  encoder_stuck_[w] = stuck;
}

void OmniPlant::step() noexcept {
  begin_step();
  world_->step(h_);
  end_step();
}

void OmniPlant::begin_step() noexcept {
  const bool on_ground = !lifted_;
  // 1. Motors and the friction inside each wheel. The step is implicit in the end-of-step speed w1:
  //    J (w1 - w0) = h (g v - B w1) - (friction and traction impulses),  g = eta K / R,
  //    B = g K + b (back-EMF and viscous), so every impulse acts on the inertia J + h B.
  bool limit_changed = false;
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    WheelParams& p = params_[i];
    WheelState& w = wheels_[i];
    const double k = p.motor.torque_constant;
    const double v = terminal_voltage(duty_[i], battery_v_, drop_v_);
    double omega = (p.inertia * w.omega_rad_s + p.drive_gain_h * v) / p.implicit_inertia;
    double current = (v - k * omega) / p.motor.resistance_ohm;
    // A bridge that coasts at zero duty leaves the motor open: no current, no back-EMF braking.
    // A failed motor (motor_open_) is open whatever the duty.
    const bool open =
        motor_open_[i] || bridge_open_[i] || (coast_at_zero_pwm_ && duty_[i] == 0.0);
    const bool limited = open || std::abs(current) > p.motor.current_limit_a;
    if (limited) {
      current = open ? 0.0 : sign(current) * p.motor.current_limit_a;
      omega = (p.inertia * w.omega_rad_s + h_ * motor_torque(p.motor, current)) /
              (p.inertia + h_ * viscous_nm_s_);
    }
    if (limited != p.current_limited) {
      p.current_limited = limited;
      p.step_inertia = limited ? p.inertia + h_ * viscous_nm_s_ : p.implicit_inertia;
      limit_changed = true;
    }
    // Dry friction in the air acts on the wheel alone: an impulse toward rest that can stop the
    // wheel but not reverse it. On the ground it is solved with the traction (solve_contacts).
    if (!on_ground) {
      const double momentum = p.step_inertia * omega;
      const double cap = coulomb_nm_ * h_;
      omega = std::abs(momentum) <= cap ? 0.0 : omega - sign(momentum) * cap / p.step_inertia;
    }
    w.omega_rad_s = omega;
    w.voltage_v = v;
    w.current_a = current;  // at the limit, or 0 when open; otherwise set at the step's end (5.)
  }
  if (limit_changed) {
    update_drive_mass();
  }

  // 2. Traction, in the body frame at the centre of mass.
  if (on_ground) {
    const b2Rot& q = chassis_->GetTransform().q;
    const double c = q.c;
    const double s = q.s;
    const b2Vec2 v_W = chassis_->GetLinearVelocity();
    double v[3] = {c * v_W.x + s * v_W.y, -s * v_W.x + c * v_W.y,
                   static_cast<double>(chassis_->GetAngularVelocity())};
    solve_contacts(v);
    chassis_->SetLinearVelocity(b2Vec2(static_cast<float>(c * v[0] - s * v[1]),
                                       static_cast<float>(s * v[0] + c * v[1])));
    chassis_->SetAngularVelocity(static_cast<float>(v[2]));
  }

}

void OmniPlant::end_step() noexcept {
  // 3. Box2D has moved the chassis and resolved its contacts (PlantWorld::step). Only touching
  //    ones count, and with none touching (touching_, kept by the world) there is nothing to walk:
  //    in a team the list holds a contact for every robot near enough, most of them apart.
  in_contact_ = false;
  const b2ContactEdge* first = touching_ > 0 ? chassis_->GetContactList() : nullptr;
  for (const b2ContactEdge* edge = first; edge != nullptr; edge = edge->next) {
    const b2Contact* contact = edge->contact;
    if (!contact->IsTouching()) {
      continue;
    }
    in_contact_ = true;
    const b2Manifold* manifold = contact->GetManifold();
    for (int k = 0; k < manifold->pointCount; ++k) {
      contact_impulse_n_s_ += manifold->points[k].normalImpulse;
    }
  }

  // 4. Wheel angles and encoders.
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    wheels_[i].angle_rad += wheels_[i].omega_rad_s * h_;
    encoders_[i].update(wheels_[i].angle_rad);
  }

  // 5. The current and the energy of the step. The motor torque of the implicit step is
  //    g (v - K w1) at the end-of-step speed w1, traction and friction included, so the current that
  //    drove the step is (v - K w1) / R; taken before the impulses it would be first-order wrong in
  //    h (docs/metrics.md, energy_j). A current-limited or open motor keeps its fixed current.
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const WheelParams& p = params_[i];
    WheelState& w = wheels_[i];
    if (!p.current_limited) {
      w.current_a = (w.voltage_v - p.motor.torque_constant * w.omega_rad_s) / p.motor.resistance_ohm;
    }
    energy_j_ += w.voltage_v * w.current_a * h_;
  }
}

void OmniPlant::solve_contacts(double v[3]) noexcept {
  // The rollers first: each wheel resists sliding across itself, up to c_roll N h (one pass; these
  // impulses are two orders below the drive impulses).
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const WheelParams& p = params_[i];
    const double slide = p.lateral[0] * v[0] + p.lateral[1] * v[1] + p.lateral[2] * v[2];
    const double cap = p.roller_cap;
    const double impulse = slide < -p.roller_sure ? cap
                           : slide > p.roller_sure ? -cap
                                                   : std::clamp(-slide / p.lateral_mass_inv, -cap, cap);
    v[0] += p.lateral[0] * impulse * mass_inv_;
    v[1] += p.lateral[1] * impulse * mass_inv_;
    v[2] += p.lateral[2] * impulse * inertia_inv_;
    wheels_[i].roller_force_n = impulse / h_;
  }

  // Dry friction in each wheel and no slip along each drive direction, solved together exactly by
  // an active set: each wheel either sticks (friction holds it at rest, |J' w* - r lambda| <= F) or
  // turns (friction F opposes it, sign sigma). For a guess of the states the drive impulses solve
  // one 3x3 system, A_mask lambda = s', whose inverse was computed beforehand for each of the eight
  // stick patterns; the guess starts from the last step's states and is corrected until consistent.
  double w_star[3];
  double friction_cap[3];
  double j_v[3];
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const WheelParams& p = params_[k];
    w_star[i] = wheels_[k].omega_rad_s;
    friction_cap[i] = p.friction_cap;
    j_v[i] = p.drive[0] * v[0] + p.drive[1] * v[1] + p.drive[2] * v[2];
  }
  unsigned mask = stick_mask_;
  double lambda[3] = {0, 0, 0};
  bool solved = false;
  for (int round = 0; round < kMaxActiveSetRounds && !solved; ++round) {
    double rhs[3];
    for (int i = 0; i < 3; ++i) {
      const WheelParams& p = params_[static_cast<std::size_t>(i)];
      if ((mask >> i) & 1U) {
        rhs[i] = -j_v[i];  // the wheel is held: r w = 0
      } else {
        const double sigma = sign(p.step_inertia * w_star[i]);
        // sigma (cap / J') is (sigma cap) / J' to the bit: sigma is +-1, and a quotient's sign
        // does not change its rounding.
        rhs[i] = p.radius_m * (w_star[i] - sigma * p.friction_dw) - j_v[i];
      }
    }
    const auto& a_inv = drive_mass_inv_by_mask_[mask];
    bool over_cap = false;
    for (int i = 0; i < 3; ++i) {
      lambda[i] = a_inv[i][0] * rhs[0] + a_inv[i][1] * rhs[1] + a_inv[i][2] * rhs[2];
      over_cap = over_cap || std::abs(lambda[i]) > params_[static_cast<std::size_t>(i)].traction_cap;
    }
    unsigned next_mask = 0;
    bool consistent = true;
    for (int i = 0; i < 3; ++i) {
      const WheelParams& p = params_[static_cast<std::size_t>(i)];
      const double momentum = p.step_inertia * w_star[i] - p.radius_m * lambda[i];
      const bool sticks = std::abs(momentum) <= friction_cap[i];
      next_mask |= static_cast<unsigned>(sticks) << i;
      if (!sticks && !((mask >> i) & 1U) &&
          (momentum < 0.0) != (p.step_inertia * w_star[i] < 0.0)) {
        consistent = false;  // friction would have reversed the wheel: not this state
      }
    }
    if (next_mask == mask && consistent) {
      if (over_cap) {
        break;  // the states are right but a wheel skids: the skidding solve handles the caps
      }
      solved = true;
    } else {
      mask = next_mask;
    }
  }
  if (!solved) {
    solve_contacts_skidding(v, w_star, friction_cap, j_v, mask, lambda);
    return;
  }
  stick_mask_ = mask;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const WheelParams& p = params_[k];
    WheelState& w = wheels_[k];
    v[0] += p.drive[0] * lambda[i] * mass_inv_;
    v[1] += p.drive[1] * lambda[i] * mass_inv_;
    v[2] += p.drive[2] * lambda[i] * inertia_inv_;
    if ((mask >> i) & 1U) {
      w.omega_rad_s = 0.0;
    } else {
      const double sigma = sign(p.step_inertia * w_star[i]);
      w.omega_rad_s = w_star[i] - (p.radius_m * lambda[i] + sigma * friction_cap[i]) / p.step_inertia;
    }
    w.traction_force_n = lambda[i] / h_;
  }
  for (int i = 0; i < 3; ++i) {
    WheelState& w = wheels_[static_cast<std::size_t>(i)];
    const WheelParams& p = params_[static_cast<std::size_t>(i)];
    w.slip_m_s =
        p.radius_m * w.omega_rad_s - (p.drive[0] * v[0] + p.drive[1] * v[1] + p.drive[2] * v[2]);
  }
}

void OmniPlant::solve_contacts_skidding(double v[3], const double w_star[3],
                                        const double friction_cap[3], const double j_v[3],
                                        unsigned mask_guess, const double lambda_guess[3]) noexcept {
  // A wheel skids: the stick/turn states above do not hold, the drive impulses meet their caps.
  // All of it is one box-constrained LCP of six unknowns, x = (lambda_1..3, f_1..3), the drive
  // impulses (|lambda_i| <= mu N_i h) and the friction impulses in the wheels (|f_i| <= F_i), with
  // u = (-slip_1..3, spin_1..3) = W x + q (docs/simulator.md, "The contact step"):
  //   -s_i = sum_j A_ij lambda_j - (r_i / J'_i) f_i + J_i v - r_i w*_i,
  //    w_i = (f_i - r_i lambda_i) / J'_i + w*_i,
  // A = J M^-1 J' + diag(r^2 / J'). W is the Delassus matrix of wheels and chassis, positive
  // definite, so the solution is unique; solve_box_lcp finds it exactly, starting from the states
  // of the stick/turn solve's last guess, with a drive impulse it found beyond its cap at the cap.
  ++skid_solves_;
  std::array<LcpBound, kMaxLcpSize> state{};
  BoxLcp lcp;
  lcp.n = 6;
  for (int i = 0; i < 3; ++i) {
    const WheelParams& p = params_[static_cast<std::size_t>(i)];
    const double cap = p.traction_cap;
    for (int j = 0; j < 3; ++j) {
      lcp.w[i][j] = drive_mass_[i][j];
    }
    lcp.w[i][3 + i] = -p.radius_m / p.step_inertia;
    lcp.w[3 + i][i] = lcp.w[i][3 + i];
    lcp.w[3 + i][3 + i] = 1.0 / p.step_inertia;
    lcp.q[i] = j_v[i] - p.radius_m * w_star[i];
    lcp.q[3 + i] = w_star[i];
    lcp.lo[i] = -cap;
    lcp.hi[i] = cap;
    lcp.lo[3 + i] = -friction_cap[i];
    lcp.hi[3 + i] = friction_cap[i];
    const auto k = static_cast<std::size_t>(i);
    if (std::abs(lambda_guess[i]) > cap) {
      state[k] = lambda_guess[i] > 0.0 ? LcpBound::kUpper : LcpBound::kLower;
    }
    // A turning wheel's friction opposes its momentum after the drive impulse.
    const double momentum = p.step_inertia * w_star[i] - p.radius_m * lambda_guess[i];
    state[3 + k] = (mask_guess >> i) & 1U ? LcpBound::kFree
                   : momentum > 0.0       ? LcpBound::kLower
                                          : LcpBound::kUpper;
  }
  double x[kMaxLcpSize] = {};
  const BoxLcpResult result = solve_box_lcp(lcp, state, x);
  lcp_solves_ += result.solves;
  if (!result.solved) {
    ++contact_solve_failures_;  // cannot happen for a positive definite W; the step keeps x as is
  }
  stick_mask_ = 0;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const WheelParams& p = params_[k];
    WheelState& w = wheels_[k];
    const double lambda = x[i];
    v[0] += p.drive[0] * lambda * mass_inv_;
    v[1] += p.drive[1] * lambda * mass_inv_;
    v[2] += p.drive[2] * lambda * inertia_inv_;
    const bool held = state[3 + k] == LcpBound::kFree && friction_cap[i] > 0.0;
    w.omega_rad_s = held ? 0.0 : w_star[i] + (x[3 + i] - p.radius_m * lambda) / p.step_inertia;
    stick_mask_ |= static_cast<unsigned>(held) << i;
    w.traction_force_n = lambda / h_;
  }
  for (int i = 0; i < 3; ++i) {
    WheelState& w = wheels_[static_cast<std::size_t>(i)];
    const WheelParams& p = params_[static_cast<std::size_t>(i)];
    w.slip_m_s =
        p.radius_m * w.omega_rad_s - (p.drive[0] * v[0] + p.drive[1] * v[1] + p.drive[2] * v[2]);
  }
}

Pose2 OmniPlant::pose() const noexcept {
  const b2Vec2 p = chassis_->GetPosition();
  return {p.x, p.y, chassis_->GetAngle()};
}

Twist2 OmniPlant::twist_B() const noexcept {
  const b2Rot& q = chassis_->GetTransform().q;
  const b2Vec2 v_W = chassis_->GetLinearVelocity();  // of the centre of mass
  const double w = chassis_->GetAngularVelocity();
  const double vx = q.c * v_W.x + q.s * v_W.y;
  const double vy = -q.s * v_W.x + q.c * v_W.y;
  // The body origin sits at -c from the centre of mass: v_o = v_cm + w x (-c).
  return {vx + w * com_B_[1], vy - w * com_B_[0], w};
}

}  // namespace omni::plant
