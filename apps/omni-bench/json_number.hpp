#pragma once
// A number for a JSON file: JSON has no NaN or infinity, so a value that is not finite is null
// (what the files' readers, and docs/metrics.md, take as "no number").

#include <cmath>

#include <nlohmann/json.hpp>

namespace omni::apps {

inline nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace omni::apps
