#pragma once
// Private to omni::config: reading, writing and documenting a struct from its field table
// (omni/core/field_table.hpp). Every kind of member a table may point at is read, written and
// documented here, once; the tables themselves live with their structs (robot_config_fields.hpp).

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "omni/core/checks.hpp"
#include "omni/core/field_table.hpp"
#include "omni/core/se2.hpp"
#include "omni/plant/robot_config_fields.hpp"
#include "yaml_reader.hpp"

namespace omni::config::detail {

template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};

/// Numbers by name (a controller's parameters): a flow map of numbers in the file.
using NamedNumbers = std::map<std::string, double>;

template <typename T>
struct IsArray : std::false_type {};
template <std::size_t N>
struct IsArray<std::array<double, N>> : std::true_type {};

/// An optional member (a number or a per-wheel list): no default; written, read and documented as
/// its value when given.
template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

/// T, or what an optional T holds.
template <typename T>
struct Held {
  using type = T;
};
template <typename T>
struct Held<std::optional<T>> {
  using type = T;
};

/// A table's member type: T for a Field whose member points at a T.
template <typename S, typename M>
using MemberType = std::remove_reference_t<decltype(std::declval<S&>().*std::declval<M>())>;

/// Whether a field's member is a T.
template <typename T, typename S, typename M>
bool holds(const Field<S, M>& f) {
  return std::visit([](auto member) { return std::is_same_v<MemberType<S, decltype(member)>, T>; },
                    f.member);
}

// ---------------------------------------------------------------------------------------------
// Text of values, as files hold them.

/// The shortest text that reads back as the same double.
inline std::string num(double value) { return format_value(value); }

/// Radians as degrees with 15 significant digits, so that 120 deg is written as 120.
inline std::string deg(double rad) {
  std::ostringstream text;
  text.precision(15);
  text << rad_to_deg(rad);
  return text.str();
}

template <std::size_t N>
std::string list(const std::array<double, N>& values, bool in_degrees) {
  std::string out = "[";
  for (std::size_t i = 0; i < N; ++i) {
    out += (i ? ", " : "") + (in_degrees ? deg(values[i]) : num(values[i]));
  }
  return out + "]";
}

template <typename S, typename M>
std::string flow_map(const S& value, std::span<const Field<S, M>> fields);

/// Text in double quotes with YAML's escapes: any string reads back as itself.
inline std::string quoted(const std::string& text) {
  YAML::Emitter out;
  out << YAML::DoubleQuoted << text;
  return out.c_str();
}

/// A leaf or nested member's value as a file writes it on one line.
template <typename S, typename M, typename T>
std::string text_of(const Field<S, M>& f, const T& value) {
  if constexpr (std::is_same_v<T, double>) {
    return f.in_degrees ? deg(value) : num(value);
  } else if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
    return std::to_string(value);
  } else if constexpr (IsOptional<T>::value) {
    return value ? text_of(f, *value) : "";
  } else if constexpr (IsArray<T>::value) {
    return list(value, f.in_degrees);
  } else if constexpr (std::is_same_v<T, plant::ZeroPwm>) {
    return plant::to_string(value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return quoted(value);
  } else if constexpr (std::is_same_v<T, NamedNumbers>) {
    std::string out = "{";
    for (const auto& [name, number] : value) {
      out += (out.size() > 1 ? ", " : "") + name + ": " + num(number);
    }
    return out + "}";
  } else if constexpr (IsVector<T>::value) {
    return value.empty() ? "[]" : "[...]";
  } else {
    return flow_map(value, plant::fields_of<T>());
  }
}

/// "{x_m: 0, y_m: 0, theta_deg: 0}".
template <typename S, typename M>
std::string flow_map(const S& value, std::span<const Field<S, M>> fields) {
  std::string out = "{";
  for (const Field<S, M>& f : fields) {
    out += (out.size() > 1 ? ", " : "") + std::string(f.key) + ": ";
    out += std::visit([&](auto member) { return text_of(f, value.*member); }, f.member);
  }
  return out + "}";
}

// ---------------------------------------------------------------------------------------------
// Reading.

/// Appends to *defaulted every key under path that a file left out: each leaf of a nested map,
/// a list as a whole. Optional members have no default and are not listed.
template <typename S, typename M>
void record_defaults(const std::string& path, std::span<const Field<S, M>> fields,
                     std::vector<std::string>* defaulted) {
  if (defaulted == nullptr) {
    return;
  }
  for (const Field<S, M>& f : fields) {
    const std::string key = Reader::join(path, f.key);
    std::visit(
        [&](auto member) {
          using T = MemberType<S, decltype(member)>;
          if constexpr (IsOptional<T>::value) {
            return;
          } else if constexpr (std::is_same_v<T, Pose2>) {
            record_defaults(key, plant::fields_of<T>(), defaulted);
          } else {
            defaulted->push_back(key);
          }
        },
        f.member);
  }
}

/// The keys of a table, for Reader::expect_map.
template <typename S, typename M>
std::vector<std::string> keys_of(std::span<const Field<S, M>> fields) {
  std::vector<std::string> keys;
  for (const Field<S, M>& f : fields) {
    keys.emplace_back(f.key);
  }
  return keys;
}

template <typename S, typename M>
void read_fields(Reader& r, const YAML::Node& node, const std::string& path, S& out,
                 std::span<const Field<S, M>> fields, std::vector<std::string>* defaulted,
                 const std::vector<std::string>& extra_keys = {});
template <typename S, typename M>
void read_present(Reader& r, const YAML::Node& node, const std::string& path, S& out,
                  std::span<const Field<S, M>> fields, std::vector<std::string>* defaulted);

/// Reads one member present in node (the map at path). Values are remembered under the member's
/// name, as validate() names it, and shown under the file's key and unit when that differs.
template <typename S, typename M, typename T>
void read_value(Reader& r, const YAML::Node& node, const std::string& path, const Field<S, M>& f,
                T& value, std::vector<std::string>* defaulted) {
  const std::string key = Reader::join(path, f.key);
  const std::string member = Reader::join(path, f.member_name());
  if constexpr (std::is_same_v<T, double>) {
    if (f.in_degrees) {
      r.degrees(node, path, f.key, value, member);
    } else {
      r.number(node, path, f.key, value, member);
      if (member != key) {
        r.alias(member, key, 1.0, "");
      }
    }
  } else if constexpr (IsOptional<T>::value) {
    typename T::value_type v{};
    read_value(r, node, path, f, v, defaulted);
    value = v;
  } else if constexpr (std::is_same_v<T, int>) {
    r.integer(node, path, f.key, value);
  } else if constexpr (std::is_same_v<T, bool>) {
    r.boolean(node, path, f.key, value);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    r.seed(node, path, f.key, value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    r.text(node, path, f.key, value);
  } else if constexpr (std::is_same_v<T, NamedNumbers>) {
    const YAML::Node items = node[f.key];
    if (!items.IsMap()) {
      r.fail(items.Mark(), key, "expected a map of numbers by name, e.g. {kff: 0.9}");
    }
    value.clear();
    for (const auto& item : items) {
      std::string name;
      if (!item.first.IsScalar() || (name = item.first.Scalar()).empty()) {
        r.fail(item.first.Mark(), key, "expected a name as each key");
      }
      double number = 0.0;
      r.number(items, key, name.c_str(), number, Reader::join(member, name));
      value[name] = number;
    }
  } else if constexpr (IsArray<T>::value) {
    r.numbers(node, path, f.key, value, member, f.in_degrees ? deg_to_rad(1.0) : 1.0);
  } else if constexpr (std::is_same_v<T, plant::ZeroPwm>) {
    std::string text;
    r.text(node, path, f.key, text);
    if (!plant::parse_zero_pwm(text, value)) {
      r.fail(node[f.key].Mark(), key, "'" + text + "': allowed brake, coast");
    }
  } else if constexpr (IsVector<T>::value) {
    using Item = typename T::value_type;
    const YAML::Node items = node[f.key];
    if (!items.IsSequence()) {
      r.fail(items.Mark(), key, std::string("expected a list of ") + f.key);
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
      Item item;
      read_fields(r, items[i], key + "[" + std::to_string(i) + "]", item, plant::fields_of<Item>(),
                  defaulted);
      value.push_back(item);
    }
  } else {
    read_fields(r, node[f.key], key, value, plant::fields_of<T>(), defaulted);
  }
}

/// Reads node, a map at path, into out by its table: unknown keys refused (extra_keys are allowed
/// too, for the caller to read), keys left out keep out's values and are listed in *defaulted.
template <typename S, typename M>
void read_fields(Reader& r, const YAML::Node& node, const std::string& path, S& out,
                 std::span<const Field<S, M>> fields, std::vector<std::string>* defaulted,
                 const std::vector<std::string>& extra_keys) {
  std::vector<std::string> allowed = keys_of(fields);
  allowed.insert(allowed.end(), extra_keys.begin(), extra_keys.end());
  r.expect_map(node, path, allowed);
  r.remember(path, node.Mark());
  read_present(r, node, path, out, fields, defaulted);
}

/// The part of read_fields after the key check: the members node gives are read, the others
/// listed in *defaulted.
template <typename S, typename M>
void read_present(Reader& r, const YAML::Node& node, const std::string& path, S& out,
                  std::span<const Field<S, M>> fields, std::vector<std::string>* defaulted) {
  for (const Field<S, M>& f : fields) {
    if (!node[f.key]) {
      record_defaults(path, std::span<const Field<S, M>>(&f, 1), defaulted);
      continue;
    }
    std::visit([&](auto member) { read_value(r, node, path, f, out.*member, defaulted); },
               f.member);
  }
}

// ---------------------------------------------------------------------------------------------
// Writing.

/// Whether a value is still the default: leaves compare equal; a list counts only while empty (a
/// defaulted list is the empty one); a start pose compares member by member.
template <typename T>
bool equal_values(const T& a, const T& b) {
  if constexpr (IsVector<T>::value) {
    return a.empty() && b.empty();
  } else if constexpr (std::is_same_v<T, Pose2>) {
    return a.x == b.x && a.y == b.y && a.theta == b.theta;
  } else {
    return a == b;
  }
}

/// The keys of a flow map left at their defaults, "# default" for all or "# default: a, b".
template <typename S, typename M>
std::string default_mark(const S& value, const S& dflt, std::span<const Field<S, M>> fields,
                         const std::string& path, const std::set<std::string>& defaulted) {
  std::vector<std::string> keys;
  for (const Field<S, M>& f : fields) {
    std::visit(
        [&](auto member) {
          if (defaulted.count(Reader::join(path, f.key)) != 0 &&
              equal_values(value.*member, dflt.*member)) {
            keys.emplace_back(f.key);
          }
        },
        f.member);
  }
  if (keys.empty()) {
    return "";
  }
  if (keys.size() == fields.size()) {
    return "  # default";
  }
  std::string out = "  # default:";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    out += (i ? ", " : " ") + keys[i];
  }
  return out;
}

/// Writes value's members, one "<indent><key>: <value>" line each, in table order, but for the
/// keys in skip (a member that another replaces). A key listed in defaulted whose value is still
/// dflt's gets a trailing "# default"; a key in notes that note as a comment.
template <typename S, typename M>
void write_fields(std::ostream& y, const S& value, const S& dflt,
                  std::span<const Field<S, M>> fields, const std::string& path,
                  const std::string& indent, const std::set<std::string>& defaulted,
                  const std::set<std::string>& skip = {},
                  const std::map<std::string, std::string>& notes = {}) {
  for (const Field<S, M>& f : fields) {
    const std::string key = Reader::join(path, f.key);
    if (skip.count(key) != 0) {
      continue;
    }
    std::visit(
        [&](auto member) {
          using T = MemberType<S, decltype(member)>;
          const T& v = value.*member;
          const T& d = dflt.*member;
          const bool is_default = defaulted.count(key) != 0 && equal_values(v, d);
          if constexpr (IsOptional<T>::value) {
            if (v) {
              y << indent << f.key << ": " << text_of(f, *v) << "\n";
            }
          } else if constexpr (IsVector<T>::value) {
            using Item = typename T::value_type;
            y << indent << f.key << ":" << (v.empty() ? " []" : "") << (is_default ? "  # default" : "")
              << "\n";
            for (std::size_t i = 0; i < v.size(); ++i) {
              y << indent << "  - " << flow_map(v[i], plant::fields_of<Item>())
                << default_mark(v[i], Item{}, plant::fields_of<Item>(),
                                key + "[" + std::to_string(i) + "]", defaulted)
                << "\n";
            }
          } else if constexpr (std::is_same_v<T, Pose2>) {
            y << indent << f.key << ": " << flow_map(v, plant::fields_of<T>())
              << default_mark(v, d, plant::fields_of<T>(), key, defaulted) << "\n";
          } else {
            const auto note = notes.find(key);
            y << indent << f.key << ": " << text_of(f, v) << (is_default ? "  # default" : "")
              << (note == notes.end() ? "" : "  # " + note->second) << "\n";
          }
        },
        f.member);
  }
}

// ---------------------------------------------------------------------------------------------
// Documenting: rows of a markdown key table "| key | unit | default | allowed | what it is |".

/// A bound as a person reads it: 0.0005 rather than 5e-04; degrees to four digits.
inline std::string doc_number(double value, bool in_degrees) {
  char text[32];
  if (in_degrees) {
    const double d = rad_to_deg(value);
    std::snprintf(text, sizeof text, std::abs(d) >= 1000.0 ? "%.0f" : "%.4g", d);
    return text;
  }
  std::snprintf(text, sizeof text, "%.6f", value);
  std::string fixed = text;
  fixed.erase(fixed.find_last_not_of('0') + 1);
  if (!fixed.empty() && fixed.back() == '.') {
    fixed.pop_back();
  }
  return std::stod(fixed) == value && fixed.size() <= 8 ? fixed : format_value(value);
}

/// The "allowed" column of a field.
template <typename S, typename M, typename T>
std::string allowed_text(const Field<S, M>& f) {
  std::string range;
  if (f.bounds) {
    range = std::string(f.bounds->lo_open ? "(" : "[") + doc_number(f.bounds->lo, f.in_degrees) +
            ", " + doc_number(f.bounds->hi, f.in_degrees) + "]";
  }
  if constexpr (std::is_same_v<T, int>) {
    range = range.empty() ? "whole" : "whole, " + range;
  } else if constexpr (IsArray<typename Held<T>::type>::value) {
    range = range.empty() ? "" : "each " + range;
  } else if constexpr (std::is_same_v<T, bool>) {
    range = "true, false";
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    range = "whole, [0, 2^64 - 1]";
  } else if constexpr (std::is_same_v<T, plant::ZeroPwm>) {
    range = "`brake`, `coast`";
  } else if constexpr (std::is_same_v<T, std::string>) {
    range = "text";
  } else if constexpr (std::is_same_v<T, NamedNumbers>) {
    range = "a map of numbers by name";
  } else if constexpr (std::is_same_v<T, Pose2>) {
    range = "a map of the keys below";
  } else if constexpr (IsVector<T>::value) {
    range = "a list of maps of the keys below";
  }
  if (*f.rule != '\0') {
    range += (range.empty() ? "" : ", ") + std::string(f.rule);
  }
  return range;
}

/// One row per member of fields (and of the tables nested in it), keys under path.
template <typename S, typename M>
void doc_rows(std::ostream& out, const std::string& path, const S& dflt,
              std::span<const Field<S, M>> fields) {
  for (const Field<S, M>& f : fields) {
    const std::string key = Reader::join(path, f.key);
    std::visit(
        [&](auto member) {
          using T = MemberType<S, decltype(member)>;
          const T& d = dflt.*member;
          std::string shown = text_of(f, d);
          if constexpr (IsOptional<T>::value) {
            shown = "-";
          } else if constexpr (std::is_same_v<T, plant::ZeroPwm>) {
            shown = "`" + shown + "`";
          } else if constexpr (std::is_same_v<T, std::string>) {
            shown = d.empty() ? "-" : "`" + d + "`";
          }
          const std::string unit = f.in_degrees ? "deg" : f.unit;
          out << "| `" << key << "` |" << (unit.empty() ? "" : " " + unit) << " | " << shown
              << " | " << allowed_text<S, M, T>(f) << " | " << f.doc << " |\n";
          if constexpr (std::is_same_v<T, Pose2>) {
            doc_rows(out, key, d, plant::fields_of<T>());
          } else if constexpr (IsVector<T>::value) {
            using Item = typename T::value_type;
            doc_rows(out, key + "[]", Item{}, plant::fields_of<Item>());
          }
        },
        f.member);
  }
}

}  // namespace omni::config::detail
