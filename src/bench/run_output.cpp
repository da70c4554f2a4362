#include "omni/bench/run_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "omni/core/checks.hpp"

namespace omni::bench {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The shortest text that reads back as the same double: analyze on the file recomputes the run's
// metrics exactly.
void put(std::string& out, double v) {
  out += ',';
  out += format_value(v);
}

}  // namespace

std::string telemetry_csv(const CaseRun& run) {
  std::string out =
      "time_s,cycle,segment,counts_1,counts_2,counts_3,measured_1_rad_s,measured_2_rad_s,"
      "measured_3_rad_s,setpoint_1_rad_s,setpoint_2_rad_s,setpoint_3_rad_s,pwm_1,pwm_2,pwm_3,"
      "battery_v,watchdog,odom_x_m,odom_y_m,odom_theta_rad";
  const bool truth = !run.ticks.empty() && run.ticks.front().truth.has_value();
  if (truth) {
    out += ",true_x_m,true_y_m,true_theta_rad,true_vx_mps,true_vy_mps,true_omega_rad_s,"
           "true_wheel_1_rad_s,true_wheel_2_rad_s,true_wheel_3_rad_s,energy_j";
  }
  out += '\n';
  char head[64];
  for (const TickRecord& r : run.ticks) {
    std::snprintf(head, sizeof head, "%.6f,%d,%d", r.t_s, r.cycle, r.segment);
    out += head;
    const link::Telemetry& t = r.telemetry;
    for (int i = 0; i < 3; ++i) {
      out += ',' + std::to_string(t.counts[i]);
    }
    for (int i = 0; i < 3; ++i) {
      put(out, t.measured_rad_s[i]);
    }
    for (int i = 0; i < 3; ++i) {
      put(out, t.setpoint_rad_s[i]);
    }
    for (int i = 0; i < 3; ++i) {
      out += ',' + std::to_string(t.pwm[i]);
    }
    put(out, t.battery_v);
    out += t.watchdog_tripped ? ",1" : ",0";
    put(out, r.odometry.x);
    put(out, r.odometry.y);
    put(out, r.odometry.theta);
    if (truth && r.truth) {
      const link::TruthSample& g = *r.truth;
      put(out, g.X_WB.x);
      put(out, g.X_WB.y);
      put(out, g.X_WB.theta);
      put(out, g.twist_B.vx);
      put(out, g.twist_B.vy);
      put(out, g.twist_B.omega);
      for (double w : g.wheel_speed_rad_s) {
        put(out, w);
      }
      put(out, g.energy_j);
    }
    out += '\n';
  }
  return out;
}

std::string metrics_json(const ScenarioResult& result) {
  nlohmann::json out;
  out["scenario"] = result.scenario.name;
  out["seed"] = result.seed;
  out["complete"] = result.complete();
  out["cases"] = nlohmann::json::array();
  for (const CaseResult& c : result.cases) {
    nlohmann::json j;
    j["name"] = c.run.case_name;
    j["complete"] = c.run.complete;
    if (!c.run.complete) {
      j["incomplete_reason"] = c.run.incomplete_reason;
    }
    j["metrics"] = nlohmann::json::object();
    for (const auto& [name, value] : c.metrics.values) {
      j["metrics"][name] = number(value);
    }
    j["series"] = nlohmann::json::object();
    for (const auto& [name, values] : c.metrics.series) {
      nlohmann::json list = nlohmann::json::array();
      for (double v : values) {
        list.push_back(number(v));
      }
      j["series"][name] = list;
    }
    out["cases"].push_back(j);
  }
  if (result.kinematics) {
    const KinematicsCheck& k = *result.kinematics;
    out["kinematics_check"] = {
        {"wheel_speeds_rad_s",
         {k.wheel_speeds_rad_s(0) + 0.0, k.wheel_speeds_rad_s(1) + 0.0, k.wheel_speeds_rad_s(2) + 0.0}},
        {"twist_recovered",
         {k.twist_recovered_W.vx + 0.0, k.twist_recovered_W.vy + 0.0, k.twist_recovered_W.omega + 0.0}},
        {"round_trip_error", k.round_trip_error}};
  }
  return out.dump(2) + "\n";
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temp = path.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw std::runtime_error(path.string() + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(path.string() + ": cannot rename the finished file into place");
  }
}

}  // namespace omni::bench
