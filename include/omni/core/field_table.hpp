#pragma once
// A field table: one entry per member of a configuration struct, giving the key a file spells it
// with, the member, its unit, its allowed range and a line of documentation. One list drives the
// reading and writing of files (omni::config), the range checks of validate() (the struct's own
// part) and the key tables of the docs, so that a new parameter is one line (Drake's
// Serialize(Archive*) with DRAKE_NVP, as a table). The kinds of member a table may point at are
// the part's own choice: Member is a std::variant of pointers to members of S.

#include <optional>
#include <string_view>

#include "omni/core/checks.hpp"

namespace omni {

/// The values a number may take, in its member's unit: [lo, hi], or (lo, hi] when lo_open.
struct Bounds {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
};

/// [lo, hi].
constexpr Bounds closed(double lo, double hi) { return {lo, hi, false}; }
/// (lo, hi]: a quantity that must be positive.
constexpr Bounds above(double lo, double hi) { return {lo, hi, true}; }

/// Who enforces a field's bounds.
enum class CheckedBy {
  kTable,      ///< the part's validate() checks the bounds this table gives
  kElsewhere,  ///< a lower layer checks them (core's geometry, the firmware's rules); the table
               ///< takes its numbers from there, for files and docs
  kRule,       ///< no fixed range: a rule across fields in validate(), said in Field::rule
};

/// One member of a configuration struct S.
template <typename S, typename Member>
struct Field {
  const char* key;               ///< as a file spells it, within its section: "resistance_ohm"
  Member member;                 ///< &S::resistance_ohm
  const char* unit;              ///< the member's unit ("" for none), as validate() says it
  std::optional<Bounds> bounds;  ///< allowed values in the member's unit (each, for a list)
  const char* doc;               ///< one line: what it is
  const char* rule = "";         ///< what else validate() requires, in words, or ""
  const char* name = nullptr;    ///< the member's name in validate()'s messages, when not key
  bool in_degrees = false;       ///< the file holds degrees, the member radians
  CheckedBy checked_by = CheckedBy::kTable;

  /// The name validate() gives the member: name, or the key.
  [[nodiscard]] constexpr const char* member_name() const noexcept { return name ? name : key; }
};

/// Refuses value when f's table checks its bounds and value leaves them (check_in_range, named
/// name, in f's unit). Fields without bounds, or checked elsewhere, pass.
template <typename S, typename Member>
void check_bounds(std::string_view name, double value, const Field<S, Member>& f) {
  if (f.bounds && f.checked_by == CheckedBy::kTable) {
    check_in_range(name, value, f.bounds->lo, f.bounds->hi, f.unit, f.bounds->lo_open);
  }
}

}  // namespace omni
