#include "omni/fit/sysid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <Eigen/Dense>

#include "omni/core/checks.hpp"
#include "omni/plant/dc_motor.hpp"

#include "fit_shared.hpp"

namespace omni::fit {
namespace {

// A pair of intervals is dropped where the current may have reached this share of the driver's
// limit (the plant then holds the current, not the voltage).
constexpr double kCurrentShare = 0.9;
// Passes of the instrumental-variable refinement after least squares (converged by the third).
constexpr int kInstrumentPasses = 4;
// The least speed a row's intervals need, in counts per period as well as kMinSpeedRadPerS: above
// one count a turning wheel never reads 0 (see select).
constexpr double kMinCountsPerTick = 1.5;

// One wheel in one record on a stand: per tick the terminal voltage over the interval it starts
// (NaN where the bridge leaves the motor open), per interval j (ticks j to j + 1) the mean speed
// (NaN across a gap in the sequence); what a row's current is checked with.
struct Series {
  std::vector<double> voltage_v;
  std::vector<double> mean_rad_s;
  double min_speed_rad_s = 0.0;  // kMinSpeedRadPerS, or kMinCountsPerTick, whichever is more
  double k = 0.0;                // the start's K and R of the wheel, for the current
  double r = 0.0;
  double i_max_a = 0.0;          // kCurrentShare of the limit
};

// A free value's key: "section.key", "section.key[w]" (wheel w - 1) or "section.key[a~b]".
struct KeyParts {
  std::string base;
  int wheel = -1;   // 0-based; -1 without one
  int mirror = -1;  // a mirrored pair's second wheel (it takes 2 - v)
};

KeyParts split_key(const std::string& key) {
  const std::size_t open = key.find('[');
  if (open == std::string::npos) {
    return {key, -1, -1};
  }
  KeyParts parts{key.substr(0, open), std::stoi(key.substr(open + 1)) - 1, -1};
  const std::size_t tilde = key.find('~', open);
  if (tilde != std::string::npos) {
    parts.mirror = std::stoi(key.substr(tilde + 1)) - 1;
  }
  return parts;
}

// Wheel w's series in a record on a stand; robot its case's robot, instance that robot's.
Series series_of(const Record& record, const plant::RobotConfig& robot, const plant::RobotInstance& instance, int w) {
  const auto k_w = static_cast<std::size_t>(w);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double rad_per_count = 2.0 * std::numbers::pi / robot.counts_per_rev();
  const bool coast = robot.motor.zero_pwm == plant::ZeroPwm::kCoast;
  Series s;
  s.min_speed_rad_s = std::max(kMinSpeedRadPerS, kMinCountsPerTick * rad_per_count / robot.firmware.period_s);
  s.k = instance.torque_constant[k_w];
  s.r = instance.resistance_ohm[k_w];
  s.i_max_a = kCurrentShare * robot.motor.current_limit_a;
  const auto& ticks = record.ticks;
  s.voltage_v.reserve(ticks.size());
  for (const RecordTick& tick : ticks) {
    const link::Telemetry& t = tick.telemetry;
    const int pwm = t.pwm[w];
    const double battery_v = t.battery_v > 0.0 ? t.battery_v : robot.sim.battery_v;
    const double duty = std::clamp(pwm / robot.motor.pwm_full_scale, -1.0, 1.0);
    s.voltage_v.push_back(coast && pwm == 0 ? nan
                                            : plant::terminal_voltage(duty, battery_v, robot.motor.driver_drop_v));
  }
  for (std::size_t j = 0; j + 1 < ticks.size(); ++j) {
    const link::Telemetry& a = ticks[j].telemetry;
    const link::Telemetry& b = ticks[j + 1].telemetry;
    const std::int64_t d = std::int64_t{b.counts[w]} - a.counts[w];
    s.mean_rad_s.push_back(b.sequence == a.sequence + 1U
                               ? static_cast<double>(d) * rad_per_count / robot.firmware.period_s
                               : nan);
  }
  return s;
}

// The intervals j whose pair (j, j + 1) is a row, judged on speed (the measured means, or the
// simulated ones): turning one way in both, faster than min_speed, under a voltage (no gap, no open
// bridge), below the current limit where the voltage stepped (the speed there near the interval
// before's mean) and over the pair. regress takes the rows both speeds choose: judged on the
// measured speeds alone, a start from rest is kept when its first count falls early and dropped when
// it falls late (the counts' error chooses the rows: kA +4 to +7 % on wheels 1 and 2 of the test's
// excitation, over ten seeds); on the simulated alone, rows the measured speeds put at one count a
// period came in (motor constants up to 5 % off, Coulomb friction up to 8 %); on both: the test's
// numbers (sysid_test.cpp).
std::vector<std::size_t> select(const Series& s, const std::vector<double>& speed) {
  std::vector<std::size_t> rows;
  const auto within_limit = [&s](double v, double m) { return std::abs(v - s.k * m) / s.r < s.i_max_a; };
  for (std::size_t j = 0; j + 1 < s.mean_rad_s.size(); ++j) {
    const double m0 = speed[j];
    const double m1 = speed[j + 1];
    const double before = j > 0 ? speed[j - 1] : m0;
    const double v0 = s.voltage_v[j];
    const double v1 = s.voltage_v[j + 1];
    // (NaN fails every comparison.)
    const bool turning = std::abs(m0) >= s.min_speed_rad_s && std::abs(m1) >= s.min_speed_rad_s &&
                         (m0 < 0.0) == (m1 < 0.0) && !std::isnan(s.mean_rad_s[j]) && !std::isnan(s.mean_rad_s[j + 1]);
    if (turning && within_limit(v0, before) && within_limit(v0, m0) && within_limit(v1, m0) && within_limit(v1, m1)) {
      rows.push_back(j);
    }
  }
  return rows;
}

// The plant's steps of one period: N = T / h implicit steps of h (omni_plant.cpp, step 1), in each
// of which the speed relaxes by p = 1 / (1 + h / tau), so by a = p^N in the period.
struct Steps {
  int n = 1;
  double h = 0.0;
};

Steps steps_of(double period_s, double physics_dt_s) {
  const int n = std::max(1, static_cast<int>(std::lround(period_s / physics_dt_s)));
  return {n, period_s / n};
}

double a_of_tau(double tau, Steps st) { return std::pow(1.0 + st.h / tau, -static_cast<double>(st.n)); }

// Q: an interval's mean speed is w_ss + (w_k - w_ss) Q, the mean of its end-of-step speeds:
// Q = (1/N) sum_i p^i = p (1 - a) / (N (1 - p)).
double mean_share(double a, Steps st) {
  const double p = std::pow(a, 1.0 / st.n);
  return p * (1.0 - a) / (st.n * (1.0 - p));
}

// The wheel's mean speed in every interval of a series, simulated from its voltages alone with the
// gains as the plant steps a wheel in the air (omni_plant.cpp, step 1, divided by eta K / R): N
// steps of w <- (kA w + h V) / (kA + h kV), then the dry friction's kS h / (kA + h kV) toward rest,
// which can stop the wheel but not reverse it. An open bridge has no voltage law: taken as the
// friction alone. From rest, and from the measured speed after a gap.
std::vector<double> simulated_means(const Series& s, const WheelGains& g, Steps st) {
  std::vector<double> out(s.mean_rad_s.size(), std::numeric_limits<double>::quiet_NaN());
  double omega = 0.0;
  for (std::size_t j = 0; j < s.mean_rad_s.size(); ++j) {
    if (std::isnan(s.mean_rad_s[j])) {
      omega = j + 1 < s.mean_rad_s.size() && !std::isnan(s.mean_rad_s[j + 1]) ? s.mean_rad_s[j + 1] : 0.0;
      continue;
    }
    const double v = s.voltage_v[j];
    const bool open = std::isnan(v);
    const double inertia = open ? g.ka_v_s2_per_rad : g.ka_v_s2_per_rad + st.h * g.kv_v_s_per_rad;
    const double cap = g.ks_v * st.h / inertia;
    double sum = 0.0;
    for (int i = 0; i < st.n; ++i) {
      if (!open) {
        omega = (g.ka_v_s2_per_rad * omega + st.h * v) / inertia;
      }
      omega = std::abs(omega) <= cap ? 0.0 : omega - std::copysign(cap, omega);
      sum += omega;
    }
    out[j] = sum / st.n;
  }
  return out;
}

// The regression's rows: m_k, V_k, V_k+1, sign, y = m_k+1, and the instrument for m_k.
struct Rows {
  Eigen::VectorXd m0, v0, v1, s, y, z;
};

Rows rows_of(const std::vector<Series>& series, const std::vector<std::vector<std::size_t>>& chosen,
             const std::vector<std::vector<double>>& instrument) {
  std::size_t n = 0;
  for (const auto& c : chosen) {
    n += c.size();
  }
  const auto size = static_cast<Eigen::Index>(n);
  Rows r{Eigen::VectorXd(size), Eigen::VectorXd(size), Eigen::VectorXd(size),
         Eigen::VectorXd(size), Eigen::VectorXd(size), Eigen::VectorXd(size)};
  Eigen::Index i = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    for (const std::size_t j : chosen[k]) {
      r.m0(i) = s.mean_rad_s[j];
      r.v0(i) = s.voltage_v[j];
      r.v1(i) = s.voltage_v[j + 1];
      r.s(i) = s.mean_rad_s[j] < 0.0 ? -1.0 : 1.0;
      r.y(i) = s.mean_rad_s[j + 1];
      r.z(i) = instrument[k][j];
      ++i;
    }
  }
  return r;
}

// For a given a, the other coefficients and the moment the instrument leaves:
//   y - a m_k = beta U + g s,  U = (Q - a) V_k + (1 - Q) V_k+1,  beta = 1 / kV,  g = -(1 - a) kS / kV,
// (beta, g) by least squares on U and s (the voltages are their own instruments: see regress), and
// f(a) = z . (the residual), zero at the instrumental-variable estimate.
struct AtA {
  double beta = 0.0;
  double g = 0.0;
  double f = 0.0;
  double rss = 0.0;
};

AtA at_a(const Rows& r, double a, Steps st) {
  const double q = mean_share(a, st);
  const Eigen::VectorXd u = (q - a) * r.v0 + (1.0 - q) * r.v1;
  const Eigen::VectorXd lhs = r.y - a * r.m0;
  Eigen::Matrix2d n;
  n << u.dot(u), u.dot(r.s), u.dot(r.s), r.s.dot(r.s);
  const Eigen::Vector2d c = n.ldlt().solve(Eigen::Vector2d(u.dot(lhs), r.s.dot(lhs)));
  const Eigen::VectorXd residual = lhs - c(0) * u - c(1) * r.s;
  return {c(0), c(1), r.z.dot(residual), residual.squaredNorm()};
}

// The gains where f(a) = 0, tau searched from T / 50 to 100 T (log-spaced, then bisection); of
// several roots the one with the least residual. nullopt: none with kV > 0.
std::optional<WheelGains> solve(const Rows& r, Steps st, double period_s) {
  constexpr int kGrid = 400;
  constexpr double kTauLo = 1.0 / 50.0;  // x T
  constexpr double kTauSpan = 5000.0;    // to 100 T
  std::optional<WheelGains> best;
  double best_rss = std::numeric_limits<double>::infinity();
  double tau_prev = kTauLo * period_s;
  AtA prev = at_a(r, a_of_tau(tau_prev, st), st);
  for (int i = 1; i <= kGrid; ++i) {
    const double tau = kTauLo * period_s * std::pow(kTauSpan, static_cast<double>(i) / kGrid);
    const AtA here = at_a(r, a_of_tau(tau, st), st);
    if ((prev.f < 0.0) != (here.f < 0.0)) {
      double lo = tau_prev;
      double hi = tau;
      const bool lo_negative = prev.f < 0.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = std::sqrt(lo * hi);
        ((at_a(r, a_of_tau(mid, st), st).f < 0.0) == lo_negative ? lo : hi) = mid;
      }
      const double root_tau = std::sqrt(lo * hi);
      const double a = a_of_tau(root_tau, st);
      const AtA root = at_a(r, a, st);
      if (root.rss < best_rss && root.beta > 0.0) {
        best_rss = root.rss;
        WheelGains g;
        g.estimated = true;
        g.kv_v_s_per_rad = 1.0 / root.beta;
        g.ks_v = -root.g * g.kv_v_s_per_rad / (1.0 - a);
        g.ka_v_s2_per_rad = g.kv_v_s_per_rad * root_tau;
        g.rms_residual_rad_s = std::sqrt(root.rss / static_cast<double>(r.y.size()));
        g.ticks_used = static_cast<std::size_t>(r.y.size());
        best = g;
      }
    }
    tau_prev = tau;
    prev = here;
  }
  return best;
}

// kS, kV, kA of one wheel from its series (header: the regression).
//
// Least squares first (the instrument for m_k is m_k itself, the rows chosen on the measured
// speeds), then instrumental variables. The measured mean speed m_k carries the encoder's
// quantisation, (e_k+1 - e_k) / T, which is also in the equation error (in m_k+1 and in a m_k): least
// squares pulls a down and kV up (measured on a 550-count encoder at 15 ms: kV +3 to +13 %, kS -30
// to -70 %). The instrument is the mean speed the last estimate simulates from the voltages alone
// (simulated_means), which chooses the rows with the measured speeds (select): correlated with m_k,
// not with the counts' error (Soderstrom and Stoica, "System Identification": instrumental
// variables with an auxiliary model). The voltages are their own instruments: under the PI, V_k+1
// answers m_k's error, but only by (kp + ki) x 12/255 ~ 0.02 V per rad/s, and with b1 : b2 fixed by
// a (through Q) that leaves it no direction of its own (b1 and b2 free, as four coefficients, the
// worst wheel inertia of ten seeds was 5.2 % off in place of 4.4 %, before the rows were chosen on
// both speeds).
WheelGains regress(const std::vector<Series>& series, double period_s, double physics_dt_s) {
  const Steps st = steps_of(period_s, physics_dt_s);
  std::vector<std::vector<std::size_t>> chosen;
  std::vector<std::vector<double>> instrument;
  std::size_t n = 0;
  for (const Series& s : series) {
    chosen.push_back(select(s, s.mean_rad_s));
    instrument.push_back(s.mean_rad_s);
    n += chosen.back().size();
  }
  WheelGains g;
  g.ticks_used = n;
  if (n < kMinTicks) {
    g.why_not = "turned under a known voltage in " + std::to_string(n) + " pairs of ticks on a stand, " +
                std::to_string(kMinTicks) + " needed";
    return g;
  }
  Rows r = rows_of(series, chosen, instrument);
  Eigen::MatrixXd x(r.y.size(), 3);
  x << r.m0, r.v0, r.s;
  const Eigen::Matrix3d normal = x.transpose() * x;
  const Eigen::Vector3d d = normal.diagonal().cwiseSqrt().cwiseMax(1e-300).cwiseInverse();
  const Eigen::Matrix3d scaled = d.asDiagonal() * normal * d.asDiagonal();
  const Eigen::Vector3d eigen = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scaled).eigenvalues();
  if (eigen(0) < kFlatShare * eigen(2)) {
    g.why_not = "its ticks do not tell kS, kV and kA apart (one speed, or one voltage, only)";
    return g;
  }
  std::optional<WheelGains> estimate = solve(r, st, period_s);
  for (int pass = 0; pass < kInstrumentPasses && estimate; ++pass) {
    n = 0;
    for (std::size_t k = 0; k < series.size(); ++k) {
      instrument[k] = simulated_means(series[k], *estimate, st);
      // The rows both speeds choose (see select).
      const std::vector<std::size_t> measured = select(series[k], series[k].mean_rad_s);
      const std::vector<std::size_t> simulated = select(series[k], instrument[k]);
      chosen[k].clear();
      std::set_intersection(measured.begin(), measured.end(), simulated.begin(), simulated.end(),
                            std::back_inserter(chosen[k]));
      n += chosen[k].size();
    }
    if (n < kMinTicks) {
      break;
    }
    r = rows_of(series, chosen, instrument);
    estimate = solve(r, st, period_s);
  }
  if (!estimate) {
    g.why_not = "its regression has no stable motor (no time constant from T / 50 to 100 T fits)";
    return g;
  }
  return *estimate;
}

}  // namespace

LinearStart linear_start(const std::vector<Record>& records, const plant::RobotConfig& start,
                         const std::vector<plant::FreeParameter>& free) {
  if (records.empty()) {
    throw std::invalid_argument("linear_start: no records");
  }
  LinearStart out;
  out.robot = start;

  // 1. kS, kV, kA of each wheel, from the records on a stand.
  std::array<std::vector<Series>, 3> series;
  std::optional<plant::RobotConfig> stand_robot;  // the first stand record's case robot
  for (const Record& record : records) {
    check_same_robot(record, start);
    const plant::RobotConfig robot = case_robot(record, start);
    if (!robot.sim.lifted) {
      out.notes.push_back(record.source +
                          ": not used: on the floor each wheel's torque also moves the chassis the three "
                          "share, and its friction includes the rolling resistance (the one-wheel motor "
                          "model is a stand's)");
      continue;
    }
    if (!stand_robot) {
      stand_robot = robot;
    } else if (robot.firmware.period_s != stand_robot->firmware.period_s ||
               robot.sim.physics_dt_s != stand_robot->sim.physics_dt_s) {
      out.notes.push_back(record.source + ": not used: its case runs another firmware period or physics step "
                                          "than the first record on a stand (the regression's a and Q are the period's)");
      continue;
    }
    const plant::RobotInstance instance = plant::resolve_instance(robot);
    for (int w = 0; w < kNumWheels; ++w) {
      series[static_cast<std::size_t>(w)].push_back(series_of(record, robot, instance, w));
    }
  }
  const plant::RobotConfig& timing = stand_robot ? *stand_robot : start;
  for (std::size_t w = 0; w < 3; ++w) {
    out.wheels[w] = regress(series[w], timing.firmware.period_s, timing.sim.physics_dt_s);
    if (!out.wheels[w].estimated) {
      out.notes.push_back("wheel " + std::to_string(w + 1) + ": no gains: " + out.wheels[w].why_not);
    }
  }
  const plant::ToleranceConfig& tol = start.tolerances;
  if (tol.motor_constant_sd > 0.0 || tol.resistance_sd > 0.0) {
    out.notes.push_back("the start robot draws seeded motor variation (tolerances.motor_constant_sd, "
                        "resistance_sd): the values are mapped through the first stand record's draw");
  }

  // 2. The robot's values from the gains (header: which values, and why).
  const plant::RobotInstance instance =
      plant::resolve_instance(stand_robot ? *stand_robot : start);
  const double eta = start.motor.efficiency;
  const double b_start = start.motor.viscous_friction_nm_s;
  std::array<bool, 3> k_free{false, false, false};
  const plant::FreeParameter* viscous = nullptr;
  for (const plant::FreeParameter& p : free) {
    const KeyParts key = split_key(p.key);
    const std::string& base = key.base;
    if (base == "tolerances.motor_constant_scale") {
      for (const int w : {key.wheel, key.mirror}) {
        if (w >= 0) {
          k_free[static_cast<std::size_t>(w)] = true;
        }
      }
    }
    if (base == "motor.viscous_friction_nm_s") {
      viscous = &p;
    }
  }
  // A per-robot value: the mean over the estimated wheels (of those where use(w)), weighted by ticks.
  const auto mean_over = [&](auto value_of, auto use) -> std::optional<double> {
    double sum = 0.0;
    double weight = 0.0;
    for (std::size_t w = 0; w < 3; ++w) {
      if (out.wheels[w].estimated && use(w)) {
        const auto n = static_cast<double>(out.wheels[w].ticks_used);
        sum += n * value_of(w);
        weight += n;
      }
    }
    return weight > 0.0 ? std::optional<double>(sum / weight) : std::nullopt;
  };
  const auto always = [](std::size_t) { return true; };
  const auto r_of = [&](std::size_t w) { return instance.resistance_ohm[w]; };

  // The viscous friction, from the wheels whose motor constant stays at start: b = (kV - K) eta K / R.
  const std::optional<double> b_given =
      viscous != nullptr ? mean_over(
                         [&](std::size_t w) {
                           const double k = instance.torque_constant[w];
                           return (out.wheels[w].kv_v_s_per_rad - k) * eta * k / r_of(w);
                         },
                         [&](std::size_t w) { return !k_free[w]; })
                   : std::nullopt;
  const double b_for_k = b_given ? std::clamp(*b_given, lower_of(*viscous), viscous->bounds.hi) : b_start;
  // Each wheel's K: from kV where its motor constant is free (with b as the other wheels give it, else
  // at its start), else the start's.
  std::array<double, 3> k_of{};
  std::array<std::string, 3> k_why;
  std::array<bool, 3> k_given{false, false, false};
  for (std::size_t w = 0; w < 3; ++w) {
    k_of[w] = instance.torque_constant[w];
    const WheelGains& g = out.wheels[w];
    if (!k_free[w] || !g.estimated) {
      continue;
    }
    const double r = instance.resistance_ohm[w];
    const double disc = g.kv_v_s_per_rad * g.kv_v_s_per_rad - 4.0 * r * b_for_k / eta;
    if (disc < 0.0) {
      k_why[w] = "kV " + format_value(g.kv_v_s_per_rad) + " V s/rad is below what the viscous friction " + format_value(b_for_k) +
                 " alone gives (2 sqrt(R b / eta)): no K";
      continue;
    }
    k_of[w] = 0.5 * (g.kv_v_s_per_rad + std::sqrt(disc));
    k_given[w] = true;
    k_why[w] = "from kV " + format_value(g.kv_v_s_per_rad) + " V s/rad: K = " + format_value(k_of[w]) +
               " N m/A, with the viscous friction " + format_value(b_for_k);
  }
  for (const plant::FreeParameter& p : free) {
    const KeyParts key = split_key(p.key);
    const std::string& base = key.base;
    LinearValue v{p.key, p.get(start), p.get(start), false, {}};
    std::optional<double> given;
    if (base == "tolerances.motor_constant_scale") {
      // Each wheel's scale: its start's times K / the start's K. A mirrored pair (a takes v, b
      // takes 2 - v): the mean of what each gives of v.
      double sum = 0.0;
      int count = 0;
      for (const int wheel : {key.wheel, key.mirror}) {
        if (wheel < 0) {
          continue;
        }
        const auto w = static_cast<std::size_t>(wheel);
        const double start_scale = start.tolerances.motor_constant_scale[w];
        if (k_given[w]) {
          const double scale = start_scale * k_of[w] / instance.torque_constant[w];
          sum += wheel == key.mirror ? 2.0 - scale : scale;
          ++count;
          v.why += (v.why.empty() ? "" : "; ") + k_why[w];
        } else {
          v.why += (v.why.empty() ? "" : "; ") +
                   (out.wheels[w].estimated ? k_why[w] : "wheel " + std::to_string(w + 1) + " has no gains");
        }
      }
      if (count > 0) {
        given = sum / count;
      }
    } else if (base == "motor.viscous_friction_nm_s") {
      given = b_given;
      v.why = given ? "from kV, b = (kV - K) eta K / R, with the start's K"
                    : "kV = K + R b / (eta K) is all the records give of K and b, and each wheel with gains has "
                      "its motor constant free: left at start (K was mapped with it)";
    } else if (base == "motor.coulomb_friction_nm") {
      given = mean_over([&](std::size_t w) { return out.wheels[w].ks_v * eta * k_of[w] / r_of(w); }, always);
      v.why = given ? "from kS, c = kS eta K / R" : "no wheel has gains";
    } else if (base == "motor.wheel_inertia_kg_m2") {
      given = mean_over([&](std::size_t w) { return out.wheels[w].ka_v_s2_per_rad * eta * k_of[w] / r_of(w); },
                        always);
      v.why = given ? "from kA on a stand, J = kA eta K / R" : "no wheel has gains on a stand";
    } else if (base == "tolerances.resistance_scale") {
      v.why = "R multiplies kS, kA and the viscous part of kV alongside c, J and b: without the current "
              "(not in the telemetry) voltages and speeds cannot part them";
    } else if (base == "tolerances.wheel_radius_scale") {
      v.why = "a wheel's radius moves nothing in its motor model (on a stand, nothing at all)";
    } else if (base == "sim.battery_v") {
      v.why = "the motor model's voltage is the record's battery_v: it does not tell the simulated battery";
    } else {
      v.why = "the chassis and the traction are not in a wheel's motor model";
    }
    if (given) {
      const double lo = lower_of(p);
      const double clamped = std::clamp(*given, lo, p.bounds.hi);
      if (clamped != *given) {
        v.why += "; clamped to its bound " + format_value(clamped) + " from " + format_value(*given);
      }
      v.value = clamped;
      v.given = true;
      p.set(out.robot, clamped);
    } else {
      out.notes.push_back(p.key + ": left at its start " + format_value(v.start) + ": " + v.why);
    }
    out.values.push_back(std::move(v));
  }
  return out;
}

}  // namespace omni::fit
