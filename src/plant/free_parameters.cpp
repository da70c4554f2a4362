#include "omni/plant/free_parameters.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <set>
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
  std::set<std::string> freed;  // "section.key[w]" or "section.key"
  const std::string where(field);
  for (const std::string& given : keys) {
    // section.key, section.key[w], or section.key[a~b]
    std::string name = given;
    std::optional<std::size_t> wheel;
    std::optional<std::size_t> mirror;  // the pair's second wheel
    const std::size_t open = given.find('[');
    if (open != std::string::npos) {
      const std::string index = given.substr(open + 1);
      const auto is_wheel = [](char c) { return c >= '1' && c <= '3'; };
      const bool one = index.size() == 2 && is_wheel(index[0]) && index[1] == ']';
      const bool pair = index.size() == 4 && is_wheel(index[0]) && index[1] == '~' && is_wheel(index[2]) && index[3] == ']';
      if (!one && !pair) {
        refuse(where, "'" + given + "': a wheel is [1], [2] or [3], a mirrored pair of tolerances [a~b] (e.g. [2~3])");
      }
      wheel = static_cast<std::size_t>(index[0] - '1');
      if (pair) {
        mirror = static_cast<std::size_t>(index[2] - '1');
        if (*mirror == *wheel) {
          refuse(where, "'" + given + "': a mirrored pair is of two wheels");
        }
      }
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
    if (mirror && name.rfind("tolerances.", 0) != 0) {
      refuse(where, "'" + given + "': a mirrored pair [a~b] is of a tolerance (a scale about 1), not of " + name);
    }
    if (wheel && !found->per_wheel) {
      refuse(where, "'" + given + "': " + name + " is one value for the robot, it has no per-wheel form");
    }
    // Each value (a wheel's, under a per-wheel key) freed once, alone or in a pair.
    const auto taken = [&](std::size_t w) {
      const std::string one = found->per_wheel ? name + "[" + std::to_string(w + 1) + "]" : name;
      if (!freed.insert(one).second) {
        refuse(where, "'" + given + "': " + one + " is freed twice");
      }
    };
    const auto at = found->at;
    const auto add = [&](std::size_t w) {
      taken(w);
      const std::string key = found->per_wheel ? name + "[" + std::to_string(w + 1) + "]" : name;
      out.push_back({key, found->unit, found->bounds,
                     [at, w](const RobotConfig& c) { return at(const_cast<RobotConfig&>(c), w); },
                     [at, w](RobotConfig& c, double v) { at(c, w) = v; }});
    };
    if (mirror) {
      taken(*wheel);
      taken(*mirror);
      const std::size_t a = *wheel;
      const std::size_t b = *mirror;
      // v and 2 - v both within the field's range.
      Bounds bounds = found->bounds;
      bounds.lo = std::max(bounds.lo, 2.0 - found->bounds.hi);
      bounds.hi = std::min(bounds.hi, 2.0 - found->bounds.lo);
      out.push_back({given, found->unit, bounds,
                     [at, a](const RobotConfig& c) { return at(const_cast<RobotConfig&>(c), a); },
                     [at, a, b](RobotConfig& c, double v) {
                       at(c, a) = v;
                       at(c, b) = 2.0 - v;
                     }});
    } else if (!found->per_wheel) {
      add(0);
    } else if (wheel) {
      add(*wheel);
    } else {
      for (std::size_t w = 0; w < kNumWheels; ++w) {
        add(w);
      }
    }
  }
  return out;
}

}  // namespace omni::plant
