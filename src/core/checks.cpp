#include "omni/core/checks.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace omni {

std::string format_value(double value) {
  if (std::isnan(value)) {
    return "nan";
  }
  if (std::isinf(value)) {
    return value > 0 ? "inf" : "-inf";
  }
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

void refuse(std::string_view field, double value, std::string_view allowed) {
  std::string message(field);
  message.append(" = ").append(format_value(value)).append(": ").append(allowed);
  ConfigError::Range r;
  r.value = value;
  r.allowed = std::string(allowed);
  r.is_range = false;
  throw ConfigError(std::string(field), message, r);
}

void refuse(std::string_view field, std::string_view reason) {
  std::string message(field);
  message.append(": ").append(reason);
  throw ConfigError(std::string(field), message);
}

void check_in_range(std::string_view field, double value, double lo, double hi,
                    std::string_view unit, bool lo_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    std::string allowed = "must be in ";
    allowed.append(lo_open ? "(" : "[").append(format_value(lo)).append(", ");
    allowed.append(format_value(hi)).append("]");
    if (!unit.empty()) {
      allowed.append(" ").append(unit);
    }
    std::string message(field);
    message.append(" = ").append(format_value(value)).append(": ").append(allowed);
    throw ConfigError(std::string(field), message,
                      ConfigError::Range{value, lo, hi, lo_open, std::string(unit), allowed, true});
  }
}

}  // namespace omni
