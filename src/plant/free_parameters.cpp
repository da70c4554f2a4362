#include "omni/plant/free_parameters.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <variant>

#include "omni/core/checks.hpp"
#include "omni/plant/robot_config_fields.hpp"

namespace omni::plant {
namespace {

std::string allowed_list() {
  std::string out;
  for (const std::string_view k : kFittableKeys) {
    out += (out.empty() ? "" : ", ") + std::string(k);
  }
  return out;
}

// The field of a robot-file key, `section.key`, as a way into a configuration: its unit, bounds and
// whether it holds one value per wheel. Empty for a key the robot file does not have.
struct Found {
  std::string unit;
  Bounds bounds;
  bool per_wheel = false;
  std::function<double&(RobotConfig&, std::size_t wheel)> at;
};

std::optional<Found> find_field(std::string_view section_key, std::string_view key) {
  std::optional<Found> found;
  for_each_section([&](const auto& section) {
    using S = std::remove_reference_t<decltype(RobotConfig{}.*(section.member))>;
    if (found || section_key != section.key) {
      return;
    }
    for (const RobotField<S>& f : fields_of<S>()) {
      if (key != f.key || !f.bounds) {
        continue;
      }
      const auto in_section = section.member;
      if (const auto* one = std::get_if<double S::*>(&f.member)) {
        double S::*member = *one;
        found = Found{f.unit, *f.bounds, false,
                      [in_section, member](RobotConfig& c, std::size_t) -> double& { return (c.*in_section).*member; }};
      } else if (const auto* wheels = std::get_if<PerWheel S::*>(&f.member)) {
        PerWheel S::*member = *wheels;
        found = Found{f.unit, *f.bounds, true,
                      [in_section, member](RobotConfig& c, std::size_t w) -> double& { return ((c.*in_section).*member)[w]; }};
      }
    }
  });
  return found;
}

}  // namespace

std::vector<FreeParameter> free_parameters(std::span<const std::string> keys, std::string_view field) {
  std::vector<FreeParameter> out;
  const std::string where(field);
  for (const std::string& given : keys) {
    // section.key, or section.key[w]
    std::string name = given;
    std::optional<std::size_t> wheel;
    const std::size_t open = given.find('[');
    if (open != std::string::npos) {
      const std::string index = given.substr(open + 1);
      if (index.size() != 2 || index[1] != ']' || index[0] < '1' || index[0] > '3') {
        refuse(where, "'" + given + "': a wheel is [1], [2] or [3]");
      }
      wheel = static_cast<std::size_t>(index[0] - '1');
      name = given.substr(0, open);
    }
    const bool fittable = std::find(std::begin(kFittableKeys), std::end(kFittableKeys), name) != std::end(kFittableKeys);
    const std::size_t dot = name.find('.');
    const std::optional<Found> found =
        dot == std::string::npos ? std::nullopt : find_field(std::string_view(name).substr(0, dot),
                                                             std::string_view(name).substr(dot + 1));
    if (!found) {
      refuse(where, "'" + given + "': no such robot-file key; a fit may free " + allowed_list());
    }
    if (!fittable) {
      refuse(where, "'" + given + "': a robot-file key a fit does not free (it is set, not found); a fit may free " +
                        allowed_list());
    }
    if (wheel && !found->per_wheel) {
      refuse(where, "'" + given + "': " + name + " is one value for the robot, it has no per-wheel form");
    }
    const auto add = [&](const std::string& key, std::size_t w) {
      for (const FreeParameter& p : out) {
        if (p.key == key) {
          refuse(where, "'" + given + "': " + key + " is freed twice");
        }
      }
      const auto at = found->at;
      out.push_back({key, found->unit, found->bounds, [at, w](RobotConfig& c) -> double& { return at(c, w); }});
    };
    if (!found->per_wheel) {
      add(name, 0);
    } else if (wheel) {
      add(name + "[" + std::to_string(*wheel + 1) + "]", *wheel);
    } else {
      for (std::size_t w = 0; w < kNumWheels; ++w) {
        add(name + "[" + std::to_string(w + 1) + "]", w);
      }
    }
  }
  return out;
}

}  // namespace omni::plant
