#pragma once
// One way to refuse a bad configuration value: std::invalid_argument with a message that names the
// field, shows the value as it would be written in a file, and says what is allowed.

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <string_view>

namespace omni {

/// A file that cannot be read as what it should be (a robot, scenario or measurements file, a
/// telemetry.csv, an LCM log): the message starts "<file>" (and, where known,
/// ":<line>:<column>: <key>: ") and says what is wrong and what is allowed. Bad input: the apps exit 2.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value out of range. field() is the dotted path of the value ("motor.resistance_ohm",
/// "geometry.wheel_radii_m[1]"), so that a file loader can add where in the file it stands.
class ConfigError : public std::invalid_argument {
 public:
  /// The numbers of a range refusal, so that a loader can show them in the file's own unit.
  struct Range {
    double value = 0.0;
    double lo = 0.0;
    double hi = 0.0;
    bool lo_open = false;
    std::string unit;
    std::string allowed;  ///< the rule in words, for refusals of one value that are not a range
    bool is_range = true;
  };
  ConfigError(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  ConfigError(std::string field, const std::string& message, Range range)
      : std::invalid_argument(message), field_(std::move(field)), range_(std::move(range)) {}
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  /// Set for refusals of one value (check_in_range, refuse(field, value, allowed)).
  [[nodiscard]] const std::optional<Range>& range() const noexcept { return range_; }

 private:
  std::string field_;
  std::optional<Range> range_;
};

/// The shortest text that reads back as the same double ("0.051", "nan", "inf", "-1e+30").
[[nodiscard]] std::string format_value(double value);

/// Throws ConfigError("<field> = <value>: <allowed>").
[[noreturn]] void refuse(std::string_view field, double value, std::string_view allowed);

/// Throws ConfigError("<field>: <reason>") for a rule that is not about one number.
[[noreturn]] void refuse(std::string_view field, std::string_view reason);

/// Refuses value unless it is finite and lo <= value <= hi (lo < value when lo_open), with the
/// message "<field> = <value>: must be in [lo, hi] <unit>" (or "(lo, hi]").
void check_in_range(std::string_view field, double value, double lo, double hi,
                    std::string_view unit, bool lo_open = false);

}  // namespace omni
