#pragma once
// One way to refuse a bad configuration value: std::invalid_argument with a message that names the
// field, shows the value as it would be written in a file, and says what is allowed.

#include <string>
#include <string_view>

namespace omni {

/// The shortest text that reads back as the same double ("0.051", "nan", "inf", "-1e+30").
[[nodiscard]] std::string format_value(double value);

/// Throws std::invalid_argument("<field> = <value>: <allowed>").
[[noreturn]] void refuse(std::string_view field, double value, std::string_view allowed);

/// Refuses value unless it is finite and lo <= value <= hi (lo < value when lo_open), with the
/// message "<field> = <value>: must be in [lo, hi] <unit>" (or "(lo, hi]").
void check_in_range(std::string_view field, double value, double lo, double hi,
                    std::string_view unit, bool lo_open = false);

}  // namespace omni
