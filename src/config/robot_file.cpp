#include "omni/config/robot_file.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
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

// Keys that encoder.counts_per_rev replaces.
constexpr const char* kCountKeys[] = {"pulses_per_motor_rev", "quadrature"};

// encoder.counts_per_rev, given directly, or pulses x gear ratio (x4): one or the other.
void read_counts_per_rev(Reader& r, const YAML::Node& encoder, RobotFile& file) {
  if (!encoder) {
    return;
  }
  const YAML::Node direct = encoder["counts_per_rev"];
  const YAML::Node pulses = encoder["pulses_per_motor_rev"];
  // The firmware's counts-per-revolution rule is reported where the counts are set.
  r.remember("firmware.counts_per_rev", (direct ? direct : pulses ? pulses : encoder).Mark());
  if (!direct) {
    return;
  }
  for (const char* key : kCountKeys) {
    if (encoder[key]) {
      r.fail(Reader::key_mark(encoder, key), std::string("encoder.") + key,
             std::string("give encoder.counts_per_rev or ") + key +
                 ", not both: keep counts_per_rev (counts per wheel turn, as the datasheet gives "
                 "them), or drop it and keep pulses_per_motor_rev (x gear_ratio, x4 with "
                 "quadrature)");
    }
    std::erase(file.defaulted_keys, std::string("encoder.") + key);  // replaced, not defaulted
  }
}

// K and R, which datasheet numbers replace.
constexpr const char* kMotorConstantKeys[] = {"torque_constant_nm_per_a", "resistance_ohm"};

// The motor's datasheet numbers, when the file gives them in place of K and R: K and R resolved
// from them (plant::motor_constants) and kept on record.
void read_datasheet(Reader& r, const YAML::Node& motor, RobotFile& file) {
  const auto datasheet_fields = plant::fields_of<plant::MotorDatasheet>();
  const auto given = std::find_if(datasheet_fields.begin(), datasheet_fields.end(),
                                  [&motor](const auto& f) { return motor[f.key].IsDefined(); });
  if (given == datasheet_fields.end()) {
    return;
  }
  for (const char* key : kMotorConstantKeys) {
    if (motor[key]) {
      r.fail(Reader::key_mark(motor, key), std::string("motor.") + key,
             std::string("give ") + key + " or the datasheet numbers (here motor." + given->key +
                 "), not both: the datasheet numbers set torque_constant_nm_per_a and "
                 "resistance_ohm");
    }
    std::erase(file.defaulted_keys, std::string("motor.") + key);  // derived, not defaulted
  }
  plant::MotorDatasheet d;
  detail::read_present(r, motor, "motor", d, datasheet_fields, nullptr);
  // A derived value out of range is shown where the numbers it came from stand.
  r.remember("motor.torque_constant_nm_per_a", motor["no_load_speed_rad_s"]
                                                   ? motor["no_load_speed_rad_s"].Mark()
                                                   : motor.Mark());
  r.remember("motor.resistance_ohm", motor["stall_current_a"] ? motor["stall_current_a"].Mark()
                                     : motor["stall_torque_nm"] ? motor["stall_torque_nm"].Mark()
                                                                : motor.Mark());
  try {
    const plant::MotorConstants k = plant::motor_constants(d, file.config.motor.efficiency);
    file.config.motor.torque_constant_nm_per_a = k.torque_constant_nm_per_a;
    file.config.motor.resistance_ohm = k.resistance_ohm;
  } catch (const ConfigError& e) {
    const std::string field = e.field();
    if (field == "motor.torque_constant_nm_per_a" || field == "motor.resistance_ohm") {
      const char* from = field == "motor.torque_constant_nm_per_a"
                             ? "motor.no_load_speed_rad_s"
                             : (d.stall_current_a ? "motor.stall_current_a" : "motor.stall_torque_nm");
      r.fail(r.where(field), from, std::string(e.what()) + " (derived from the datasheet numbers)");
    }
    r.fail_config(e);
  }
  file.motor_datasheet = d;
}

void read_config(Reader& r, const YAML::Node& root, RobotFile& file) {
  RobotConfig& c = file.config;
  std::vector<std::string>* defaulted = &file.defaulted_keys;
  std::vector<std::string> top = {"name"};
  plant::for_each_section([&top](const auto& section) { top.emplace_back(section.key); });
  top.emplace_back(plant::kKickerSectionKey);
  r.expect_map(root, "", top);
  if (root["name"]) {
    r.text(root, "", "name", c.name);
  } else if (const std::string stem = std::filesystem::path(file.source).stem().string();
             !stem.empty()) {
    c.name = stem;
  }
  const std::vector<std::string> datasheet_keys =
      detail::keys_of(plant::fields_of<plant::MotorDatasheet>());
  plant::for_each_section([&](const auto& section) {
    const bool motor = std::string_view(section.key) == "motor";
    if (const YAML::Node n = root[section.key]) {
      detail::read_fields(r, n, section.key, c.*section.member, table(section), defaulted,
                          motor ? datasheet_keys : std::vector<std::string>{});
    } else {
      detail::record_defaults(section.key, table(section), defaulted);
    }
  });
  // The kicker is a part a robot has or has not: a section left out is no kicker, not defaults.
  if (const YAML::Node n = root[plant::kKickerSectionKey]) {
    c.kicker.emplace();
    detail::read_fields(r, n, plant::kKickerSectionKey, *c.kicker,
                        plant::fields_of<plant::KickerConfig>(), defaulted);
  }
  if (const YAML::Node motor = root["motor"]) {
    read_datasheet(r, motor, file);
  }
  read_counts_per_rev(r, root["encoder"], file);
}

// Every key of a robot file, as record_defaults lists them.
void record_all_defaults(std::vector<std::string>& keys) {
  plant::for_each_section(
      [&keys](const auto& section) { detail::record_defaults(section.key, table(section), &keys); });
}

std::string write_robot(const RobotConfig& c, const std::set<std::string>& defaulted,
                        const std::optional<plant::MotorDatasheet>& datasheet = std::nullopt) {
  std::map<std::string, std::string> notes;
  if (datasheet) {
    notes["motor.torque_constant_nm_per_a"] =
        "from the datasheet: " + detail::num(*datasheet->rated_voltage_v) + " V / " +
        detail::num(*datasheet->no_load_speed_rad_s) + " rad/s no-load";
    notes["motor.resistance_ohm"] =
        datasheet->stall_current_a
            ? "from the datasheet: " + detail::num(*datasheet->rated_voltage_v) + " V / " +
                  detail::num(*datasheet->stall_current_a) + " A stall"
            : "from the datasheet: efficiency x K x " + detail::num(*datasheet->rated_voltage_v) +
                  " V / " + detail::num(*datasheet->stall_torque_nm) + " N m stall";
  }
  const RobotConfig defaults;
  std::set<std::string> replaced;  // keys a file may not give beside what c gives
  if (c.encoder.counts_per_rev) {
    for (const char* key : kCountKeys) {
      replaced.insert(std::string("encoder.") + key);
    }
  }
  std::ostringstream y;
  // As yaml-cpp writes it where that reads back as itself, else in double quotes with escapes (a
  // carriage return written raw read back as a line break: found by fuzz_robot_file).
  // A name that yaml-cpp writes plain but cannot read back ("me:\r", found by fuzz_robot_file) is
  // quoted as well.
  std::ostringstream plain;
  plain << YAML::Node(c.name);
  bool same = false;
  try {
    const YAML::Node back = YAML::Load("name: " + plain.str() + "\nnext: 0\n");
    same = back["name"] && back["name"].IsScalar() && back["name"].Scalar() == c.name;
  } catch (const YAML::Exception&) {
    same = false;
  }
  y << "name: " << (same ? plain.str() : detail::quoted(c.name)) << "\n";
  plant::for_each_section([&](const auto& section) {
    y << section.key << ":\n";
    detail::write_fields(y, c.*section.member, defaults.*section.member, table(section),
                         section.key, "  ", defaulted, replaced, notes);
  });
  if (c.kicker) {
    y << plant::kKickerSectionKey << ":\n";
    detail::write_fields(y, *c.kicker, plant::KickerConfig{}, plant::fields_of<plant::KickerConfig>(),
                         plant::kKickerSectionKey, "  ", defaulted, replaced, notes);
  }
  return y.str();
}

}  // namespace

RobotFile parse_robot_file(const std::string& yaml_text, const std::string& source) {
  RobotFile file;
  file.source = source;
  return detail::parse_document<RobotFile>(
      yaml_text, source, true, file, read_config,
      [](const RobotFile& f) { plant::validate(f.config); });
}

RobotFile load_robot_file(const std::string& path) {
  return parse_robot_file(detail::read_text_file(path, "robot file"), path);
}

RobotFile load_robot_file_or_default(const std::string& path) {
  if (!path.empty()) {
    return load_robot_file(path);
  }
  RobotFile file;
  record_all_defaults(file.defaulted_keys);
  return file;
}

plant::RobotConfig load_robot_config(const std::string& path) {
  return load_robot_file(path).config;
}

plant::RobotConfig load_robot_or_default(const std::string& path) {
  return load_robot_file_or_default(path).config;
}

plant::RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source) {
  return parse_robot_file(yaml_text, source).config;
}

std::string to_yaml(const plant::RobotConfig& config) { return write_robot(config, {}); }

std::string to_yaml(const RobotFile& file) {
  return write_robot(file.config, {file.defaulted_keys.begin(), file.defaulted_keys.end()},
                     file.motor_datasheet);
}

std::vector<std::string> defaults_used(const RobotFile& file) {
  const std::set<std::string> left_out(file.defaulted_keys.begin(), file.defaulted_keys.end());
  std::vector<std::string> out;
  std::set<std::string> grouped;  // keys already said as part of a group
  // A group is every key record_defaults lists under one prefix.
  const auto group = [&](const std::string& prefix, const std::vector<std::string>& keys) {
    if (keys.empty() ||
        !std::all_of(keys.begin(), keys.end(), [&](const auto& k) { return left_out.count(k); })) {
      return false;
    }
    out.push_back(prefix + " (all keys)");
    grouped.insert(keys.begin(), keys.end());
    return true;
  };
  plant::for_each_section([&](const auto& section) {
    std::vector<std::string> keys;
    detail::record_defaults(section.key, table(section), &keys);
    if (group(section.key, keys)) {
      return;
    }
    for (const auto& f : table(section)) {
      if (detail::holds<Pose2>(f)) {
        std::vector<std::string> nested;
        const std::string prefix = std::string(section.key) + "." + f.key;
        detail::record_defaults(prefix, plant::fields_of<Pose2>(), &nested);
        group(prefix, nested);
      }
    }
  });
  for (const std::string& key : file.defaulted_keys) {
    if (grouped.count(key) == 0) {
      out.push_back(key);
    }
  }
  return out;
}

std::string defaults_line(const RobotFile& file) {
  if (file.source.empty()) {
    return "robot: built-in defaults (no robot file)";
  }
  const std::vector<std::string> used = defaults_used(file);
  if (used.empty()) {
    return "";
  }
  std::string line = "robot " + file.source + ": defaults used for ";
  for (std::size_t i = 0; i < used.size(); ++i) {
    line += (i ? ", " : "") + used[i];
  }
  return line;
}

std::string robot_keys_markdown() {
  const RobotConfig defaults;
  std::ostringstream out;
  out << "| key | unit | default | allowed | what it is |\n"
      << "| --- | --- | --- | --- | --- |\n"
      << "| `name` | | the file's name without folder and .yaml | text | a label for reports; the "
         "built-in defaults are named `"
      << defaults.name << "` |\n";
  plant::for_each_section([&](const auto& section) {
    out << "| **" << section.key << "** | | | | " << section.doc << " |\n";
    detail::doc_rows(out, section.key, defaults.*section.member, table(section));
    if (std::string_view(section.key) == "motor") {
      detail::doc_rows(out, "motor", plant::MotorDatasheet{},
                       plant::fields_of<plant::MotorDatasheet>());
    }
  });
  out << "| **" << plant::kKickerSectionKey << "** | | | | " << plant::kKickerSectionDoc << " |\n";
  detail::doc_rows(out, plant::kKickerSectionKey, plant::KickerConfig{},
                   plant::fields_of<plant::KickerConfig>());
  return out.str();
}

}  // namespace omni::config
