#pragma once
// For the tests that replace every number of a YAML file with bad ones: finds the lines of the form
// "<indent><key>: <number or [list]>  # comment" ("- " may lead a key). Plain string work: std::regex
// trips a GCC 12 false warning under ASan.

#include <optional>
#include <string>
#include <vector>

namespace omni::config::testing {

struct ValueLine {
  std::string lead;   ///< indent, with "- " where the key opens a list item
  std::string key;
  std::string value;  ///< the number, or the whole [list]
};

inline std::optional<ValueLine> value_line(const std::string& l) {
  const std::size_t key_at = l.find_first_not_of(" -");
  const std::size_t colon = l.find(": ");
  if (key_at == std::string::npos || colon == std::string::npos || colon <= key_at ||
      l.find_first_not_of("abcdefghijklmnopqrstuvwxyz_", key_at) != colon) {
    return std::nullopt;
  }
  const std::size_t value_at = l.find_first_not_of(' ', colon + 1);
  if (value_at == std::string::npos) {
    return std::nullopt;
  }
  ValueLine v{l.substr(0, key_at), l.substr(key_at, colon - key_at), {}};
  if (l[value_at] == '[') {
    const std::size_t close = l.find(']', value_at);
    if (close == std::string::npos) {
      return std::nullopt;
    }
    v.value = l.substr(value_at, close - value_at + 1);
    return v;
  }
  const std::size_t end = l.find_first_not_of("-0123456789.e", value_at);
  v.value = l.substr(value_at, end == std::string::npos ? std::string::npos : end - value_at);
  const std::size_t rest = l.find_first_not_of(' ', value_at + v.value.size());
  if (v.value.empty() || (rest != std::string::npos && l[rest] != '#')) {
    return std::nullopt;  // a word (brake, true, paper), not a number
  }
  return v;
}

/// The line with its value (the first element of a list) replaced by bad.
inline std::string with_value(const ValueLine& v, const std::string& bad) {
  if (v.value[0] != '[') {
    return v.lead + v.key + ": " + bad;
  }
  const std::size_t comma = v.value.find(',');
  return v.lead + v.key + ": [" + bad + (comma == std::string::npos ? "]" : v.value.substr(comma));
}

inline std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) {
    text += l + "\n";
  }
  return text;
}

}  // namespace omni::config::testing
