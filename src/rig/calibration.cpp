#include "omni/rig/calibration.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "omni/firmware/portable.hpp"

namespace omni::rig {
namespace {

const std::vector<double>* find_series(const bench::Metrics& m, const std::string& name) {
  for (const auto& [key, values] : m.series) {
    if (key == name) {
      return &values;
    }
  }
  return nullptr;
}

// A metric's per-cycle displacements (cm, cm, deg, world frame) in the start's frame (m, m, rad).
std::vector<bench::Displacement> in_start_frame(const std::vector<double>& dx_cm, const std::vector<double>& dy_cm,
                                                const std::vector<double>& dtheta_deg, const Pose2& start) {
  const double c = std::cos(start.theta);
  const double s = std::sin(start.theta);
  std::vector<bench::Displacement> out;
  for (std::size_t k = 0; k < dx_cm.size(); ++k) {
    const double x = dx_cm[k] / 100.0;
    const double y = dy_cm[k] / 100.0;
    out.push_back({c * x + s * y, -s * x + c * y, deg_to_rad(dtheta_deg[k])});
  }
  return out;
}

}  // namespace

bench::ReturnRecord recorded_returns(const bench::ScenarioResult& result, const Pose2& start, ReturnSource source) {
  const std::string prefix = source == ReturnSource::kTruth ? "return_error.true" : "return_error.odometry";
  bench::ReturnRecord record;
  record.continuous = true;
  for (const bench::CaseResult& r : result.cases) {
    const std::string& name = r.run.case_name;
    const auto* dx = find_series(r.metrics, prefix + ".per_cycle_dx_cm");
    const auto* dy = find_series(r.metrics, prefix + ".per_cycle_dy_cm");
    const auto* dtheta = find_series(r.metrics, prefix + ".per_cycle_dtheta_deg");
    if (dx == nullptr || dy == nullptr || dtheta == nullptr || dx->empty()) {
      const std::string why = r.metrics.reason(prefix + ".centroid_cm");
      throw std::invalid_argument("case " + name + ": no return errors from " +
                                  (source == ReturnSource::kTruth ? "ground truth" : "the odometry") +
                                  (why.empty() ? std::string(" (the scenario needs metrics: {return_error: true})")
                                               : ": " + why));
    }
    record.runs[name] = in_start_frame(*dx, *dy, *dtheta, start);
    if (source == ReturnSource::kTruth) {
      const auto* ox = find_series(r.metrics, "return_error.odometry.per_cycle_dx_cm");
      const auto* oy = find_series(r.metrics, "return_error.odometry.per_cycle_dy_cm");
      const auto* otheta = find_series(r.metrics, "return_error.odometry.per_cycle_dtheta_deg");
      if (ox != nullptr && oy != nullptr && otheta != nullptr && ox->size() == dx->size()) {
        record.odometry[name] = in_start_frame(*ox, *oy, *otheta, start);
      }
    }
  }
  return record;
}

void attach_recorded(std::vector<bench::CalibrationCase>& cases, const bench::ScenarioResult& result,
                     double counts_per_rev) {
  const double rad_per_count = 2.0 * std::numbers::pi / counts_per_rev;
  for (bench::CalibrationCase& c : cases) {
    const bench::CaseResult* r = result.find(c.name);
    if (r == nullptr || r->run.ticks.size() < 2) {
      throw std::invalid_argument("case " + c.name + ": no ticks of its run to take the wheel turns from");
    }
    const std::vector<bench::TickRecord>& ticks = r->run.ticks;
    c.recorded.assign(static_cast<std::size_t>(c.cycles), {});
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      const auto cycle = static_cast<std::size_t>(ticks[i].cycle);
      if (cycle >= c.recorded.size()) {
        continue;
      }
      std::array<double, 3> dphi{};
      for (std::size_t w = 0; w < 3; ++w) {
        dphi[w] = rad_per_count * firmware::count_delta(ticks[i].telemetry.counts[w], ticks[i - 1].telemetry.counts[w]);
      }
      c.recorded[cycle].push_back(dphi);
    }
  }
}

plant::RobotConfig with_odometry_correction(const plant::RobotConfig& robot, const bench::OdometryFactors& f) {
  plant::RobotConfig out = robot;
  const std::string mark = " (odometry calibrated)";
  if (out.name.size() < mark.size() || out.name.compare(out.name.size() - mark.size(), mark.size(), mark) != 0) {
    out.name += mark;
  }
  out.geometry = bench::corrected(robot.geometry, f);
  for (std::size_t i = 0; i < 3; ++i) {
    out.tolerances.wheel_radius_scale[i] = robot.tolerances.wheel_radius_scale[i] / f.radius[i];
  }
  out.tolerances.base_radius_scale = robot.tolerances.base_radius_scale / f.base;
  plant::validate(out);
  return out;
}

}  // namespace omni::rig
