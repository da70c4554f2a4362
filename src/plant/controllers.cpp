#include "omni/plant/controllers.hpp"

#include <algorithm>
#include <cctype>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <stdexcept>
#include <utility>

#include "omni/core/checks.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {
namespace {

// What a registration holds, wheel or body alike.
template <typename Kind>
struct Registry {
  std::shared_mutex mutex;
  std::map<std::string, Kind> kinds;
};

Registry<WheelControllerKind>& wheel_registry() {
  static Registry<WheelControllerKind> registry;
  return registry;
}

Registry<BodyControllerKind>& body_registry() {
  static Registry<BodyControllerKind> registry;
  return registry;
}

bool well_formed(const std::string& name, bool dash) {
  if (name.empty() || name.size() > 40 || std::islower(static_cast<unsigned char>(name[0])) == 0) {
    return false;
  }
  return std::all_of(name.begin(), name.end(), [dash](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return std::islower(c) != 0 || std::isdigit(c) != 0 || ch == '_' || (dash && ch == '-');
  });
}

template <typename Kind>
void add(Registry<Kind>& registry, Kind kind, const char* built_in, const char* what) {
  const std::string where = std::string("register_") + what + "(\"" + kind.name + "\")";
  if (!well_formed(kind.name, true)) {
    throw std::invalid_argument(where +
                                ": a name must be 1 to 40 of a-z, 0-9, '_' and '-', from a letter");
  }
  if (kind.name == built_in) {
    throw std::invalid_argument(where + ": \"" + built_in + "\" is the built-in one");
  }
  if (!kind.make) {
    throw std::invalid_argument(where + ": make() is empty");
  }
  std::set<std::string> keys;
  for (const ControllerParameter& p : kind.parameters) {
    if (!well_formed(p.key, false)) {
      throw std::invalid_argument(where + ": parameter \"" + p.key +
                                  "\": a key must be 1 to 40 of a-z, 0-9 and '_', from a letter");
    }
    if (!keys.insert(p.key).second) {
      throw std::invalid_argument(where + ": parameter \"" + p.key + "\" is given twice");
    }
    if (!(p.lo <= p.default_value && p.default_value <= p.hi)) {
      throw std::invalid_argument(where + ": parameter \"" + p.key + "\": its default " +
                                  format_value(p.default_value) + " is outside [" +
                                  format_value(p.lo) + ", " + format_value(p.hi) + "]");
    }
  }
  std::unique_lock lock(registry.mutex);
  const std::string name = kind.name;
  if (!registry.kinds.emplace(name, std::move(kind)).second) {
    throw std::invalid_argument(where + ": a controller of that name is registered already");
  }
}

template <typename Kind>
std::vector<std::string> names(Registry<Kind>& registry, const char* built_in) {
  std::vector<std::string> out{built_in};
  std::shared_lock lock(registry.mutex);
  for (const auto& [name, kind] : registry.kinds) {
    out.push_back(name);
  }
  return out;
}

// The registered kind of a name (nullopt for the built-in one).
template <typename Kind>
std::optional<Kind> find(Registry<Kind>& registry, const std::string& name, const char* built_in,
                         const char* field) {
  if (name == built_in) {
    return std::nullopt;
  }
  std::shared_lock lock(registry.mutex);
  const auto it = registry.kinds.find(name);
  if (it == registry.kinds.end()) {
    std::string known = built_in;
    for (const auto& [other, kind] : registry.kinds) {
      known += ", " + other;
    }
    refuse(field, "'" + name + "' is not a controller this program knows (it knows " + known +
                      "; a controller of one's own is registered by one's own program, "
                      "docs/own-controller.md)");
  }
  return it->second;
}

// The parameters of the chosen controllers, with the robot file's values over the defaults.
ControllerParams params_of(const std::vector<ControllerParameter>& parameters,
                           const ControllerParams& given) {
  ControllerParams out;
  for (const ControllerParameter& p : parameters) {
    const auto it = given.find(p.key);
    out[p.key] = it == given.end() ? p.default_value : it->second;
  }
  return out;
}

}  // namespace

void register_wheel_controller(WheelControllerKind kind) {
  add(wheel_registry(), std::move(kind), kBuiltInWheelController, "wheel_controller");
}

void register_body_controller(BodyControllerKind kind) {
  add(body_registry(), std::move(kind), kBuiltInBodyController, "body_controller");
}

std::vector<std::string> wheel_controller_names() {
  return names(wheel_registry(), kBuiltInWheelController);
}

std::vector<std::string> body_controller_names() {
  return names(body_registry(), kBuiltInBodyController);
}

void check_controllers(const RobotConfig& config) {
  const FirmwareSettings& f = config.firmware;
  const auto wheels = find(wheel_registry(), f.wheel_controller, kBuiltInWheelController,
                           "firmware.wheel_controller");
  const auto body = find(body_registry(), f.body_controller, kBuiltInBodyController,
                         "firmware.body_controller");
  std::vector<ControllerParameter> parameters;
  if (wheels) {
    parameters = wheels->parameters;
  }
  if (body) {
    parameters.insert(parameters.end(), body->parameters.begin(), body->parameters.end());
  }
  for (const auto& entry : f.controller_params) {
    const std::string& key = entry.first;  // a plain reference: clang captures no structured binding
    const double value = entry.second;
    const std::string field = "firmware.controller_params." + key;
    const auto p = std::find_if(parameters.begin(), parameters.end(),
                                [&key](const ControllerParameter& q) { return q.key == key; });
    if (p == parameters.end()) {
      std::string known;
      for (const ControllerParameter& q : parameters) {
        known += (known.empty() ? "" : ", ") + q.key;
      }
      refuse(field, "is not a parameter of wheel controller '" + f.wheel_controller +
                        "' or body controller '" + f.body_controller + "' (" +
                        (known.empty() ? std::string("they take none") : "they take " + known) +
                        ")");
    }
    check_in_range(field, value, p->lo, p->hi, p->unit);
  }
}

MadeControllers make_controllers(const RobotConfig& config) {
  check_controllers(config);
  const FirmwareSettings& f = config.firmware;
  MadeControllers made;
  if (const auto wheels = find(wheel_registry(), f.wheel_controller, kBuiltInWheelController,
                               "firmware.wheel_controller")) {
    made.wheels = wheels->make(params_of(wheels->parameters, f.controller_params), config);
    if (!made.wheels) {
      throw std::runtime_error("wheel controller '" + f.wheel_controller + "': make() gave none");
    }
  }
  if (const auto body = find(body_registry(), f.body_controller, kBuiltInBodyController,
                             "firmware.body_controller")) {
    made.body = body->make(params_of(body->parameters, f.controller_params), config);
    if (!made.body) {
      throw std::runtime_error("body controller '" + f.body_controller + "': make() gave none");
    }
  }
  return made;
}

bool uses_built_in_controllers(const RobotConfig& config) {
  return config.firmware.wheel_controller == kBuiltInWheelController &&
         config.firmware.body_controller == kBuiltInBodyController;
}

}  // namespace omni::plant
