#include "omni/config/measurements_file.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "yaml_reader.hpp"

namespace omni::config {
namespace {

using detail::Reader;

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    out += (out.empty() ? "" : ", ") + n;
  }
  return out;
}

bool known(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// What a measured value of a report id can be on a small robot, wide, so that a unit slip (cm
// typed as m) or a sign is caught where it was typed. lo_open: lo itself is not allowed.
struct Allowed {
  double lo;
  double hi;
  bool lo_open;
  const char* unit;
};

Allowed allowed_for(const std::string& id) {
  if (id.starts_with("sec42.")) {
    return {-1000.0, 1000.0, false, "rad/s"};  // a wheel speed, either way
  }
  if (id.ends_with("overshoot_pct")) {
    return {0.0, 1000.0, false, "%"};
  }
  if (id.starts_with("table1.")) {
    return {0.0, 3600.0, true, "s"};  // a rise or settling time
  }
  if (id.starts_with("table2.")) {
    return {0.0, 1000.0, false, "cm"};  // an end-point error
  }
  if (id == "table3.max_linear_velocity") {
    return {0.0, 20.0, true, "m/s"};
  }
  if (id == "table3.max_linear_acceleration") {
    return {0.0, 100.0, true, "m/s^2"};
  }
  if (id == "table3.max_angular_velocity") {
    return {0.0, 200.0, true, "rad/s"};
  }
  if (id == "table3.max_angular_acceleration") {
    return {0.0, 1000.0, true, "rad/s^2"};
  }
  if (id == "fig9.drift_y_m") {
    return {-2.5, 2.5, false, "m"};  // across 2.5 m of travel
  }
  if (id == "fig10.direction_deg") {
    return {-180.0, 360.0, false, "deg"};
  }
  return {-180.0, 180.0, false, "deg"};  // fig10.angle_error_deg
}

// return_errors: {scenario, placed_back, position_sd_cm, heading_sd_deg, runs: {case: [[dx_cm, dy_cm,
// dtheta_deg], ...]}}.
bench::ReturnErrors read_return_errors(Reader& r, const YAML::Node& node) {
  const std::string path = "return_errors";
  r.expect_map(node, path, {"scenario", "placed_back", "position_sd_cm", "heading_sd_deg", "runs"});
  bench::ReturnErrors e;
  r.text(node, path, "scenario", e.scenario);
  if (!node["placed_back"]) {
    r.fail(node.Mark(), path + ".placed_back",
           "missing: true when each run started from the start mark (the robot put back by hand), false when "
           "each ran on from where the last ended (as `omni-bench run umbmark-omni` drives them)");
  }
  r.boolean(node, path, "placed_back", e.placed_back);
  for (const auto& [key, out, scale] : {std::tuple{"position_sd_cm", &e.position_sd_m, 0.01},
                                        std::tuple{"heading_sd_deg", &e.heading_sd_rad, deg_to_rad(1.0)}}) {
    if (node[key]) {
      double v = NAN;
      r.number(node, path, key, v);
      if (!std::isfinite(v) || v <= 0.0 || v > 1000.0) {
        r.fail(node[key].Mark(), path + "." + key, "expected a number in (0, 1000]");
      }
      *out = v * scale;
    }
  }
  const YAML::Node runs = node["runs"];
  if (!runs || !runs.IsMap() || runs.size() == 0) {
    r.fail((runs ? runs : node).Mark(), path + ".runs",
           "expected a map of case name: list of [dx_cm, dy_cm, dtheta_deg], one per run");
  }
  for (const auto& item : runs) {
    const std::string name = item.first.Scalar();
    const std::string key = path + ".runs." + name;
    if (!item.second.IsSequence() || item.second.size() == 0 || item.second.size() > 10000) {
      r.fail(item.second.Mark(), key, "expected a list of 1 to 10000 runs, each [dx_cm, dy_cm, dtheta_deg]");
    }
    std::vector<bench::Displacement>& out = e.errors[name];
    for (std::size_t i = 0; i < item.second.size(); ++i) {
      const YAML::Node run = item.second[i];
      const std::string at = key + "[" + std::to_string(i) + "]";
      if (!run.IsSequence() || run.size() != 3) {
        r.fail(run.Mark(), at, "expected [dx_cm, dy_cm, dtheta_deg]: where the robot stopped minus where it was sent");
      }
      double v[3] = {NAN, NAN, NAN};
      for (std::size_t k = 0; k < 3; ++k) {
        try {
          v[k] = run[k].IsScalar() ? run[k].as<double>() : NAN;
        } catch (const YAML::Exception&) {
          v[k] = NAN;
        }
        if (!std::isfinite(v[k]) || std::abs(v[k]) > 1e5) {
          r.fail(run[k].Mark(), at + "[" + std::to_string(k) + "]", "expected a finite number within +-1e5");
        }
      }
      out.push_back({v[0] / 100.0, v[1] / 100.0, deg_to_rad(v[2])});
    }
  }
  return e;
}

void read_measurements(Reader& r, const YAML::Node& root, bench::Measurements& m) {
  r.expect_map(root, "", {"source", "values", "series", "resolution", "return_errors"});
  r.text(root, "", "source", m.source);
  if (const YAML::Node values = root["values"]) {
    if (!values.IsMap()) {
      r.fail(values.Mark(), "values", "expected a map of report id: number");
    }
    for (const auto& item : values) {
      const std::string id = item.first.Scalar();
      const std::string key = "values." + id;
      if (!known(bench::measurable_ids(), id)) {
        r.fail(item.first.Mark(), key, "not a report id; allowed: " + listed(bench::measurable_ids()));
      }
      double v = NAN;
      r.number(values, "values", id.c_str(), v);
      if (!std::isfinite(v)) {
        r.fail(item.second.Mark(), key, "expected a finite number");
      }
      const Allowed a = allowed_for(id);
      if (v < a.lo || v > a.hi || (a.lo_open && v == a.lo)) {
        r.fail(item.second.Mark(), key,
               format_value(v) + " " + a.unit + " is out of " + (a.lo_open ? "(" : "[") + format_value(a.lo) + ", " +
                   format_value(a.hi) + "] " + a.unit + " (in " + a.unit + ": a unit slip?)");
      }
      m.values[id] = v;
    }
  }
  if (const YAML::Node series = root["series"]) {
    if (!series.IsMap()) {
      r.fail(series.Mark(), "series", "expected a map of series name: list of numbers");
    }
    for (const auto& item : series) {
      const std::string name = item.first.Scalar();
      const std::string key = "series." + name;
      if (!known(bench::measurable_series(), name)) {
        r.fail(item.first.Mark(), key, "not a series; allowed: " + listed(bench::measurable_series()));
      }
      if (!item.second.IsSequence() || item.second.size() == 0 || item.second.size() > 10000) {
        r.fail(item.second.Mark(), key, "expected a list of 1 to 10000 numbers");
      }
      std::vector<double> values;
      for (std::size_t i = 0; i < item.second.size(); ++i) {
        const YAML::Node element = item.second[i];
        const std::string at = key + "[" + std::to_string(i) + "]";
        double v = NAN;
        try {
          v = element.IsScalar() ? element.as<double>() : NAN;
        } catch (const YAML::Exception&) {
          v = NAN;
        }
        if (!std::isfinite(v) || v < 0.0) {
          r.fail(element.Mark(), at, "expected a finite distance >= 0 cm");
        }
        values.push_back(v);
      }
      m.series[name] = std::move(values);
    }
  }
  if (const YAML::Node resolution = root["resolution"]) {
    if (!resolution.IsMap()) {
      r.fail(resolution.Mark(), "resolution", "expected a map of report id or series name: number");
    }
    for (const auto& item : resolution) {
      const std::string id = item.first.Scalar();
      const std::string key = "resolution." + id;
      if (!known(bench::measurable_ids(), id) && !known(bench::measurable_series(), id)) {
        r.fail(item.first.Mark(), key, "not a report id or series; allowed: " + listed(bench::measurable_ids()) +
                                           ", " + listed(bench::measurable_series()));
      }
      double v = NAN;
      r.number(resolution, "resolution", id.c_str(), v);
      if (!std::isfinite(v) || v <= 0.0) {
        r.fail(item.second.Mark(), key, "expected a finite number > 0 (how finely it was measured, in its unit)");
      }
      m.resolution[id] = v;
    }
  }
  if (const YAML::Node returns = root["return_errors"]) {
    m.return_errors = read_return_errors(r, returns);
  }
  if (m.values.empty() && m.series.empty() && !m.return_errors) {
    r.fail(root.Mark(), "(top level)", "no measurements: give values, series or return_errors");
  }
}

}  // namespace

bench::Measurements parse_measurements(const std::string& yaml_text, const std::string& source) {
  bench::Measurements m = detail::parse_document<bench::Measurements>(
      yaml_text, source, false, bench::Measurements{}, read_measurements, [](const bench::Measurements&) {});
  m.file = source;
  return m;
}

bench::Measurements load_measurements(const std::string& path) {
  return parse_measurements(detail::read_text_file(path, "measurements file"), path);
}

}  // namespace omni::config
