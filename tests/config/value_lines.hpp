#pragma once
// For the tests that replace every number of a YAML file with bad ones: finds the lines of the form
// "<indent><key>: <number or [list]>  # comment" ("- " may lead a key). Plain string work: std::regex
// trips a GCC 12 false warning under ASan.

#include <optional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

/// Each number of lines in turn replaced by nan, -1e9 and 1e9 (the first element of a list), given
/// to refuse (the text -> its refusal): each must be refused on one line that names file, the line
/// and the key as the file spells it. Keys for which skip(key) holds are left alone. Returns the
/// number of fields tried.
template <typename Refuse, typename Skip>
int expect_every_value_refused(const std::vector<std::string>& lines, const std::string& file,
                               Refuse refuse, Skip skip) {
  int fields = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto v = value_line(lines[i]);
    if (!v || skip(v->key)) {
      continue;
    }
    ++fields;
    for (const char* bad : {".nan", "-1e9", "1e9"}) {
      std::vector<std::string> edited = lines;
      edited[i] = with_value(*v, bad);
      const std::string why = refuse(joined(edited));
      EXPECT_THAT(why, ::testing::StartsWith(file + ":" + std::to_string(i + 1) + ":"))
          << v->key << " = " << bad << ": " << why;
      EXPECT_THAT(why, ::testing::HasSubstr(v->key)) << bad << ": " << why;
      EXPECT_EQ(why.find('\n'), std::string::npos) << why;  // one line
    }
  }
  return fields;
}

}  // namespace omni::config::testing
