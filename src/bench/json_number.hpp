#pragma once
// A metric's number in a JSON file: the double, or null for a NaN or an infinity (JSON has neither).
// Private to omni_bench (run_output.cpp, sweep_folder.cpp).

#include <cmath>

#include <nlohmann/json.hpp>

namespace omni::bench {

inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace omni::bench
