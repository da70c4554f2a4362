#include "omni/bench/odometry_calibration.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

#include "omni/firmware/dead_reckoning.hpp"

namespace omni::bench {
namespace {

constexpr double kTiny = 1e-9;  // a leg shorter than this, m or rad, does not move

std::string segment_name(const Case& c, const Segment& s, std::size_t j) {
  return "case " + c.name + ", " + (s.name.empty() ? "sequence[" + std::to_string(j) + "]" : s.name);
}

// The believed-to-true map of body displacements: twist_true = M_true^-1 M_believed twist_believed.
Eigen::Matrix3d drive_map(const OmniGeometry& believed, const OdometryFactors& f) {
  return OmniKinematics(corrected(believed, f)).forward_matrix() * OmniKinematics(believed).inverse_matrix();
}

OdometryFactors factors_of(const Eigen::Vector4d& p) { return {{p(0), p(1), p(2)}, p(3)}; }

}  // namespace

std::vector<CalibrationCase> calibration_cases(const Scenario& scenario, const Pose2& start) {
  std::vector<CalibrationCase> out;
  for (const Case& c : cases_of(scenario)) {
    CalibrationCase cc;
    cc.name = c.name;
    cc.cycles = cycles_of(scenario, c);
    Pose2 at{};  // the odometry's goal so far, in the start's frame
    const std::vector<Segment>& sequence = sequence_of(scenario, c);
    for (std::size_t j = 0; j < sequence.size(); ++j) {
      const Segment& s = sequence[j];
      if (s.command == CommandKind::kStop) {
        continue;
      }
      if (s.command != CommandKind::kGoto) {
        throw std::invalid_argument(segment_name(c, s, j) + ": a calibration's runs are goto segments (and stops): "
                                    "their legs are what the odometry drives");
      }
      // The target in the start's frame.
      const double dx = s.motion.x_m - start.x;
      const double dy = s.motion.y_m - start.y;
      const double cs = std::cos(start.theta);
      const double sn = std::sin(start.theta);
      const Pose2 target{cs * dx + sn * dy, -sn * dx + cs * dy, deg_to_rad(s.motion.theta_deg) - start.theta};
      const double tx = target.x - at.x;
      const double ty = target.y - at.y;
      const double turn = wrap_angle(target.theta - at.theta);
      const bool moves = std::hypot(tx, ty) > kTiny;
      if (moves && std::abs(turn) > kTiny) {
        throw std::invalid_argument(segment_name(c, s, j) + ": a leg that both moves and turns; a calibration's legs "
                                    "translate at a held heading or turn in place (the wheels' turns of a mixed "
                                    "leg depend on the path it takes)");
      }
      if (moves || std::abs(turn) > kTiny) {
        const double ca = std::cos(at.theta);
        const double sa = std::sin(at.theta);
        cc.legs.push_back({ca * tx + sa * ty, -sa * tx + ca * ty, turn});
      }
      at = {target.x, target.y, at.theta + turn};
    }
    cc.commanded = at;
    if (cc.legs.empty()) {
      throw std::invalid_argument("case " + c.name + ": no goto moves the robot");
    }
    if (cc.cycles > 1 && std::hypot(at.x, at.y) > kTiny) {
      throw std::invalid_argument("case " + c.name + ": an open path (it ends " + std::to_string(std::hypot(at.x, at.y)) +
                                  " m from its start) runs one cycle in a calibration, not " +
                                  std::to_string(cc.cycles));
    }
    out.push_back(std::move(cc));
  }
  return out;
}

OmniGeometry corrected(const OmniGeometry& believed, const OdometryFactors& f) {
  OmniGeometry g = believed;
  std::array<double, kNumWheels> radii{};
  for (std::size_t i = 0; i < radii.size(); ++i) {
    radii[i] = believed.radius_of(static_cast<int>(i)) * f.radius[i];
  }
  g.wheel_radii_m = radii;
  g.base_radius_m = believed.base_radius_m * f.base;
  return g;
}

std::map<std::string, std::vector<Displacement>> predict_runs(const OmniGeometry& believed,
                                                              const OdometryFactors& factors,
                                                              const std::vector<CalibrationCase>& cases,
                                                              bool continuous,
                                                              const std::map<std::string, std::vector<Displacement>>& odometry) {
  const Eigen::Matrix3d G = drive_map(believed, factors);
  const Eigen::Matrix3d truth = OmniKinematics(corrected(believed, factors)).forward_matrix();
  std::map<std::string, std::vector<Displacement>> out;
  for (const CalibrationCase& c : cases) {
    std::vector<Displacement>& runs = out[c.name];
    const auto own = odometry.find(c.name);
    firmware::Pose<double> pose{0.0, 0.0, 0.0};
    for (int k = 0; k < c.cycles; ++k) {
      if (!continuous) {
        pose = {0.0, 0.0, 0.0};
      }
      const firmware::Pose<double> start = pose;
      if (!c.recorded.empty()) {
        for (const std::array<double, 3>& dphi : c.recorded.at(static_cast<std::size_t>(k))) {
          const Eigen::Vector3d d = truth * Eigen::Vector3d(dphi[0], dphi[1], dphi[2]);
          const double step[3] = {d(0), d(1), d(2)};
          firmware::step_pose(pose, step);
        }
        runs.push_back({pose.x - start.x, pose.y - start.y, pose.theta - start.theta});
        continue;
      }
      std::vector<Twist2> legs = c.legs;
      if (own != odometry.end() && static_cast<std::size_t>(k) < own->second.size()) {
        // The odometry's miss of the last target, in the frame the last leg starts in.
        const Displacement& said = own->second[static_cast<std::size_t>(k)];
        Twist2& last = legs.back();
        const double heading = c.commanded.theta - last.omega;
        const double mx = said.x_m - c.commanded.x;
        const double my = said.y_m - c.commanded.y;
        last.vx += std::cos(heading) * mx + std::sin(heading) * my;
        last.vy += -std::sin(heading) * mx + std::cos(heading) * my;
        last.omega += said.theta_rad - c.commanded.theta;
      }
      for (const Twist2& leg : legs) {
        const Eigen::Vector3d d = G * Eigen::Vector3d(leg.vx, leg.vy, leg.omega);
        const double step[3] = {d(0), d(1), d(2)};
        firmware::step_pose(pose, step);
      }
      runs.push_back({pose.x - start.x, pose.y - start.y, pose.theta - start.theta});
    }
  }
  return out;
}

ReturnSummary summarise(const CalibrationCase& c, const std::vector<Displacement>& runs) {
  ReturnSummary s;
  if (runs.empty()) {
    return s;
  }
  for (const Displacement& d : runs) {
    const double ex = d.x_m - c.commanded.x;
    const double ey = d.y_m - c.commanded.y;
    s.centroid_x_m += ex;
    s.centroid_y_m += ey;
    s.mean_heading_error_rad += d.theta_rad - c.commanded.theta;
    s.largest_m = std::max(s.largest_m, std::hypot(ex, ey));
  }
  const double n = static_cast<double>(runs.size());
  s.centroid_x_m /= n;
  s.centroid_y_m /= n;
  s.mean_heading_error_rad /= n;
  s.centroid_m = std::hypot(s.centroid_x_m, s.centroid_y_m);
  return s;
}

OdometryCalibration calibrate_odometry(const OmniGeometry& believed, const std::vector<CalibrationCase>& cases,
                                       const ReturnRecord& record) {
  // The cases measured, each with as many runs as it has cycles at most.
  std::vector<CalibrationCase> used;
  for (const auto& [name, runs] : record.runs) {
    const CalibrationCase* found = nullptr;
    for (const CalibrationCase& c : cases) {
      if (c.name == name) {
        found = &c;
      }
    }
    if (found == nullptr) {
      std::string known;
      for (const CalibrationCase& c : cases) {
        known += (known.empty() ? "" : ", ") + c.name;
      }
      throw std::invalid_argument("runs of case '" + name + "': the scenario has no such case (it has " + known + ")");
    }
    if (runs.empty()) {
      throw std::invalid_argument("runs of case '" + name + "': none given");
    }
    CalibrationCase c = *found;
    if (static_cast<int>(runs.size()) > c.cycles && record.continuous) {
      throw std::invalid_argument("runs of case '" + name + "': " + std::to_string(runs.size()) +
                                  " runs, but the case runs " + std::to_string(c.cycles) + " cycles");
    }
    if (!c.recorded.empty() && c.recorded.size() < runs.size()) {
      throw std::invalid_argument("runs of case '" + name + "': " + std::to_string(runs.size()) + " runs, but " +
                                  std::to_string(c.recorded.size()) + " recorded");
    }
    c.cycles = static_cast<int>(runs.size());
    used.push_back(std::move(c));
  }
  if (used.empty()) {
    throw std::invalid_argument("no runs to calibrate from");
  }
  // Residuals: each run's predicted end minus its measured end, weighted.
  const auto residuals = [&](const Eigen::Vector4d& p) {
    const auto predicted = predict_runs(believed, factors_of(p), used, record.continuous, record.odometry);
    std::vector<double> r;
    for (const CalibrationCase& c : used) {
      const std::vector<Displacement>& measured = record.runs.at(c.name);
      const std::vector<Displacement>& model = predicted.at(c.name);
      for (std::size_t k = 0; k < measured.size(); ++k) {
        r.push_back((model[k].x_m - measured[k].x_m) / record.position_sd_m);
        r.push_back((model[k].y_m - measured[k].y_m) / record.position_sd_m);
        r.push_back((model[k].theta_rad - measured[k].theta_rad) / record.heading_sd_rad);
      }
    }
    return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())).eval();
  };
  const auto jacobian = [&](const Eigen::Vector4d& p) {
    const double h = 1e-6;
    Eigen::MatrixXd J(residuals(p).size(), 4);
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d up = p;
      Eigen::Vector4d down = p;
      up(k) += h;
      down(k) -= h;
      J.col(k) = (residuals(up) - residuals(down)) / (2.0 * h);
    }
    return J;
  };

  OdometryCalibration out;
  Eigen::Vector4d p(1.0, 1.0, 1.0, 1.0);
  const Eigen::VectorXd r0 = residuals(p);
  out.residuals = static_cast<int>(r0.size());
  out.rms_before = std::sqrt(r0.squaredNorm() / static_cast<double>(r0.size()));
  // What the runs determine: a direction of the factors that moves the residuals less than
  // kUnmeasured of the best-measured one is not measured. Recorded runs close their paths only to
  // the goto's tolerance, so the common scale moves them a little even without an open path: on
  // umbmark-omni its singular value is 2e-4 of the largest without the line, 0.026 with it (seeds 1
  // and 9; the squares alone measure the base radius at 0.025).
  constexpr double kUnmeasured = 3e-3;
  const Eigen::MatrixXd J0 = jacobian(p);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J0, Eigen::ComputeFullV);
  const Eigen::Vector4d sv = svd.singularValues();
  int unmeasured = 0;
  for (int k = 0; k < 4; ++k) {
    unmeasured += sv(k) <= kUnmeasured * sv(0) ? 1 : 0;
  }
  const Eigen::Vector4d common = Eigen::Vector4d::Ones().normalized();  // the common scale
  if (unmeasured == 1 && std::abs(svd.matrixV().col(3).dot(common)) > 0.99) {
    out.scale_observed = false;
  } else if (unmeasured == 0) {
    out.scale_observed = true;
  } else {
    throw std::invalid_argument(
        "the runs do not determine the correction: they need a closed path both ways (a square clockwise and "
        "counter-clockwise: the radii's differences) and a turn on the spot (the base radius); a straight "
        "line adds the scale");
  }
  // Gauss-Newton; without an open path the mean radius factor is held at 1 by a stiff extra row.
  const double prior_weight = 1e6;
  for (out.iterations = 0; out.iterations < 30; ++out.iterations) {
    Eigen::VectorXd r = residuals(p);
    Eigen::MatrixXd J = jacobian(p);
    if (!out.scale_observed) {
      r.conservativeResize(r.size() + 1);
      J.conservativeResize(J.rows() + 1, 4);
      r(r.size() - 1) = prior_weight * ((p(0) + p(1) + p(2)) / 3.0 - 1.0);
      J.row(J.rows() - 1) << prior_weight / 3.0, prior_weight / 3.0, prior_weight / 3.0, 0.0;
    }
    const Eigen::Vector4d step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
    p += step;
    if (step.norm() < 1e-10) {
      out.converged = true;
      break;
    }
  }
  const Eigen::VectorXd r = residuals(p);
  out.rms_after = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
  out.factors = factors_of(p);
  // Standard errors from the curvature at the solution, scaled by the residuals left.
  Eigen::MatrixXd J = jacobian(p);
  const int free = out.scale_observed ? 4 : 3;
  if (!out.scale_observed) {
    J.conservativeResize(J.rows() + 1, 4);
    J.row(J.rows() - 1) << prior_weight / 3.0, prior_weight / 3.0, prior_weight / 3.0, 0.0;
  }
  const double dof = static_cast<double>(r.size() - free);
  const double s2 = dof > 0 ? r.squaredNorm() / dof : 1.0;
  const Eigen::Matrix4d covariance = s2 * (J.transpose() * J).inverse();
  for (int k = 0; k < 4; ++k) {
    out.standard_error[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, covariance(k, k)));
  }
  return out;
}

}  // namespace omni::bench
