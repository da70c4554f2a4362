#include "omni/config/robot_file.hpp"

#include <cmath>
#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "omni/core/checks.hpp"
#include "omni/plant/robot_config_fields.hpp"

#include "field_io.hpp"
#include "yaml_reader.hpp"

namespace omni::config {
namespace {

using detail::Reader;
using plant::RobotConfig;

template <typename S>
std::span<const plant::RobotField<S>> table(const plant::Section<S>& /*section*/) {
  return plant::fields_of<S>();
}

void read_config(Reader& r, const YAML::Node& root, RobotConfig& c,
                 std::vector<std::string>* defaulted) {
  std::vector<std::string> top = {"name"};
  plant::for_each_section([&top](const auto& section) { top.emplace_back(section.key); });
  r.expect_map(root, "", top);
  r.text(root, "", "name", c.name);
  plant::for_each_section([&](const auto& section) {
    if (const YAML::Node n = root[section.key]) {
      detail::read_fields(r, n, section.key, c.*section.member, table(section), defaulted);
    } else {
      detail::record_defaults(section.key, table(section), defaulted);
    }
  });
  // The firmware's counts-per-revolution rule is reported where the encoder's counts are set.
  const YAML::Node encoder = root["encoder"];
  if (encoder && encoder["pulses_per_motor_rev"]) {
    r.remember("firmware.counts_per_rev", encoder["pulses_per_motor_rev"].Mark());
  } else if (encoder) {
    r.remember("firmware.counts_per_rev", encoder.Mark());
  }
}

}  // namespace

plant::RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source) {
  return detail::parse_document<RobotConfig>(
      yaml_text, source, true,
      [](Reader& r, const YAML::Node& root, RobotConfig& c) { read_config(r, root, c, nullptr); },
      [](const RobotConfig& c) { plant::validate(c); });
}

plant::RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(detail::read_text_file(path, "robot file"), path);
}

plant::RobotConfig load_robot_or_default(const std::string& path) {
  return path.empty() ? RobotConfig{} : load_robot_config(path);
}

std::string to_yaml(const plant::RobotConfig& c) {
  const RobotConfig defaults;
  std::ostringstream y;
  y << "name: " << YAML::Node(c.name) << "\n";
  plant::for_each_section([&](const auto& section) {
    y << section.key << ":\n";
    detail::write_fields(y, c.*section.member, defaults.*section.member, table(section),
                         section.key, "  ", {});
  });
  return y.str();
}

std::string robot_keys_markdown() {
  const RobotConfig defaults;
  std::ostringstream out;
  out << "| key | unit | default | allowed | what it is |\n"
      << "| --- | --- | --- | --- | --- |\n"
      << "| `name` | | `" << defaults.name << "` | text | a label for reports |\n";
  plant::for_each_section([&](const auto& section) {
    out << "| **" << section.key << "** | | | | " << section.doc << " |\n";
    detail::doc_rows(out, section.key, defaults.*section.member, table(section));
  });
  return out.str();
}

}  // namespace omni::config
