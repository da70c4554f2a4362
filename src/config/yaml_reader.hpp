#pragma once
// Private to omni::config: a YAML walker that reads values into structs, refuses unknown keys and
// wrong types with file:line:column, and remembers where each value came from so that a rule
// broken later (in a validate()) can be reported with its line too.

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "omni/config/robot_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/core/se2.hpp"

namespace omni::config::detail {

/// Walks one document.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& key,
                         const std::string& what) const {
    std::ostringstream text;
    text << source_;
    if (!mark.is_null()) {
      text << ':' << mark.line + 1 << ':' << mark.column + 1;
    }
    text << ": " << key << ": " << what;
    throw FileError(text.str());
  }

  // Checks that node is a map whose keys are all in allowed.
  void expect_map(const YAML::Node& node, const std::string& path,
                  const std::vector<std::string>& allowed) const {
    if (!node.IsMap()) {
      fail(node.Mark(), path.empty() ? "(top level)" : path, "expected a map of keys");
    }
    for (const auto& item : node) {
      const std::string key = item.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const std::string& name : allowed) {
          list += list.empty() ? "" : ", ";
          list += name;
        }
        fail(item.first.Mark(), join(path, key), "unknown key; allowed here: " + list);
      }
    }
  }
  void expect_map(const YAML::Node& node, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    expect_map(node, path, std::vector<std::string>(allowed.begin(), allowed.end()));
  }

  // Where key itself (not its value) stands in map; the map's mark when it is not there.
  [[nodiscard]] static YAML::Mark key_mark(const YAML::Node& map, const std::string& key) {
    for (const auto& item : map) {
      if (item.first.IsScalar() && item.first.Scalar() == key) {
        return item.first.Mark();
      }
    }
    return map.Mark();
  }

  // Refuses a key that appears twice in one map, anywhere under node: yaml-cpp's map iteration
  // gives both pairs, but a lookup (node[key]) only the first, so the second would be dropped
  // without a word. Each map and list is walked once (seen holds their positions), so an alias
  // cycle (&a [*a]) or a tree of aliases costs no more than the text.
  void expect_unique_keys(const YAML::Node& node, const std::string& path,
                          std::set<std::size_t>& seen) const {
    if (!(node.IsMap() || node.IsSequence()) || !seen.insert(static_cast<std::size_t>(node.Mark().pos)).second) {
      return;
    }
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        expect_unique_keys(node[i], path + "[" + std::to_string(i) + "]", seen);
      }
      return;
    }
    std::map<std::string, YAML::Mark> first;
    for (const auto& item : node) {
      const std::string key = item.first.IsScalar() ? item.first.Scalar() : std::string();
      const std::string here = join(path, key);
      if (item.first.IsScalar()) {
        const auto [at, fresh] = first.emplace(key, item.first.Mark());
        if (!fresh) {
          const YAML::Mark& m = at->second;
          std::string where = "line " + std::to_string(m.line + 1);
          if (m.line == item.first.Mark().line) {
            where += ", column " + std::to_string(m.column + 1);
          }
          fail(item.first.Mark(), here, "duplicate key (first at " + where + ")");
        }
      }
      expect_unique_keys(item.second, here, seen);
    }
  }

  void number(const YAML::Node& parent, const std::string& path, const char* key, double& out,
              const std::string& field = {}) {
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    out = scalar_number(node, join(path, key));
    remember(field.empty() ? join(path, key) : field, node.Mark());
  }

  void degrees(const YAML::Node& parent, const std::string& path, const char* key, double& rad,
               const std::string& field) {
    double deg = rad_to_deg(rad);
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    deg = scalar_number(node, join(path, key));
    rad = deg_to_rad(deg);
    remember(field, node.Mark());
    alias(field, join(path, key), rad_to_deg(1.0), "deg");
  }

  void integer(const YAML::Node& parent, const std::string& path, const char* key, int& out) {
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    const std::string name = join(path, key);
    if (!node.IsScalar()) {
      fail(node.Mark(), name, "expected a whole number");
    }
    try {
      out = node.as<int>();
    } catch (const YAML::Exception&) {
      fail(node.Mark(), name, "expected a whole number, got '" + node.Scalar() + "'");
    }
    remember(name, node.Mark());
  }

  void seed(const YAML::Node& parent, const std::string& path, const char* key,
            std::uint64_t& out) {
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    const std::string name = join(path, key);
    const std::string text = node.IsScalar() ? node.Scalar() : std::string();
    std::size_t used = 0;
    try {
      if (text.empty() || text[0] == '-' || text[0] == '+') {
        throw std::invalid_argument(text);
      }
      out = std::stoull(text, &used, 10);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) {
      fail(node.Mark(), name, "expected a whole number in [0, 18446744073709551615], got '" + text + "'");
    }
    remember(name, node.Mark());
  }

  void boolean(const YAML::Node& parent, const std::string& path, const char* key, bool& out) {
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    const std::string name = join(path, key);
    try {
      if (!node.IsScalar()) {
        throw YAML::Exception(node.Mark(), "not a scalar");
      }
      out = node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node.Mark(), name, "expected true or false");
    }
    remember(name, node.Mark());
  }

  void text(const YAML::Node& parent, const std::string& path, const char* key, std::string& out) {
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    if (!node.IsScalar()) {
      fail(node.Mark(), join(path, key), "expected a string");
    }
    if (const std::size_t bad = first_invalid_utf8(node.Scalar()); bad != std::string::npos) {
      char what[96];
      std::snprintf(what, sizeof what, "expected UTF-8 text; byte 0x%02X at character %zu is not",
                    static_cast<unsigned>(static_cast<unsigned char>(node.Scalar()[bad])), bad + 1);
      fail(node.Mark(), join(path, key), what);
    }
    out = node.Scalar();
    remember(join(path, key), node.Mark());  // a rule on the text (a name not known) points here
  }

  // Where text stops being UTF-8 (a byte that starts no character, a sequence cut short, an
  // overlong form, a surrogate or beyond U+10FFFF), or npos. YAML is Unicode, and a file's text
  // must read back as itself when written (found by fuzz_scenario_file: a stray byte in a
  // description did not).
  static std::size_t first_invalid_utf8(const std::string& text) {
    std::size_t i = 0;
    while (i < text.size()) {
      const auto c = static_cast<unsigned char>(text[i]);
      int more = 0;
      std::uint32_t code = 0;
      if (c < 0x80) {
        ++i;
        continue;
      } else if (c >= 0xC2 && c <= 0xDF) {
        more = 1;
        code = c & 0x1Fu;
      } else if (c >= 0xE0 && c <= 0xEF) {
        more = 2;
        code = c & 0x0Fu;
      } else if (c >= 0xF0 && c <= 0xF4) {
        more = 3;
        code = c & 0x07u;
      } else {
        return i;
      }
      if (i + static_cast<std::size_t>(more) >= text.size()) {
        return i;  // cut short by the end of the text
      }
      for (int k = 1; k <= more; ++k) {
        const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
        if ((next & 0xC0u) != 0x80u) {
          return i;
        }
        code = (code << 6) | (next & 0x3Fu);
      }
      const bool overlong = (more == 2 && code < 0x800) || (more == 3 && code < 0x10000);
      if (overlong || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) {
        return i;
      }
      i += static_cast<std::size_t>(more) + 1;
    }
    return std::string::npos;
  }

  // A list of exactly N numbers; each element is remembered as field[i] (scaled by factor, e.g. deg
  // to rad).
  template <std::size_t N>
  void numbers(const YAML::Node& parent, const std::string& path, const char* key,
               std::array<double, N>& out, const std::string& field = {}, double factor = 1.0) {
    const YAML::Node node = parent[key];
    if (!node) {
      return;
    }
    const std::string name = join(path, key);
    if (!node.IsSequence() || node.size() != N) {
      fail(node.Mark(), name, "expected a list of " + std::to_string(N) + " numbers");
    }
    const std::string target = field.empty() ? name : field;
    remember(target, node.Mark());
    for (std::size_t i = 0; i < N; ++i) {
      const std::string element = name + "[" + std::to_string(i) + "]";
      out[i] = scalar_number(node[i], element) * factor;
      remember(target + "[" + std::to_string(i) + "]", node[i].Mark());
      if (target != name) {
        alias(target + "[" + std::to_string(i) + "]", element, 1.0 / factor,
              factor == 1.0 ? "" : "deg");
      }
    }
    if (target != name) {
      alias(target, name, 1.0 / factor, factor == 1.0 ? "" : "deg");
    }
  }

  // A validated field stored in another unit or under another name than the file's key (an angle
  // read in degrees and kept in radians): refusals of it are shown as the file has it.
  void alias(const std::string& field, const std::string& key, double to_file, const char* unit) {
    aliases_[field] = Alias{key, to_file, unit};
  }

  // A ConfigError from a validate(), reported at the field's line with the file's key and unit.
  [[noreturn]] void fail_config(const ConfigError& e) const {
    const auto it = aliases_.find(e.field());
    if (it == aliases_.end()) {
      // A rule's message repeats its field ("name: must not be empty"): said once after the key.
      std::string what = e.what();
      const std::string lead = e.field() + ": ";
      if (what.rfind(lead, 0) == 0) {
        what.erase(0, lead.size());
      }
      fail(where(e.field()), e.field(), what);
    }
    const Alias& a = it->second;
    // A value converted back to the file's unit, without the last bits of the round trip.
    const auto shown = [](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%.10g", v);
      return std::string(text);
    };
    std::string message = e.what();
    if (const auto& r = e.range(); r && !a.unit.empty() && r->is_range) {
      message = a.key + " = " + shown(r->value * a.to_file) + ": must be in " +
                (r->lo_open ? "(" : "[") + shown(r->lo * a.to_file) + ", " +
                shown(r->hi * a.to_file) + "] " + a.unit;
    } else if (r && !a.unit.empty()) {
      message = a.key + " = " + shown(r->value * a.to_file) + " " + a.unit + ": " + r->allowed;
    } else if (message.rfind(e.field(), 0) == 0) {
      message = a.key + message.substr(e.field().size());
    }
    fail(where(e.field()), a.key, message);
  }

  void remember(const std::string& field, const YAML::Mark& mark) { marks_[field] = mark; }

  // Where a field (as plant::validate names it) came from: the field itself, or the nearest
  // enclosing key that was read.
  [[nodiscard]] YAML::Mark where(std::string field) const {
    while (!field.empty()) {
      const auto it = marks_.find(field);
      if (it != marks_.end()) {
        return it->second;
      }
      const std::size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos) {
        break;
      }
      field.resize(cut);
    }
    return YAML::Mark::null_mark();
  }

  [[nodiscard]] const std::string& source() const noexcept { return source_; }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  double scalar_number(const YAML::Node& node, const std::string& name) const {
    if (!node.IsScalar()) {
      fail(node.Mark(), name, "expected a number");
    }
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node.Mark(), name, "expected a number, got '" + node.Scalar() + "'");
    }
  }

  struct Alias {
    std::string key;      // as in the file
    double to_file = 1.0; // stored value x to_file = the file's value
    std::string unit;     // the file's unit, when it differs
  };

  std::string source_;
  std::map<std::string, YAML::Mark> marks_;
  std::map<std::string, Alias> aliases_;
};


/// Loads yaml_text, hands the root to read(reader, root, out) with out starting as initial, then
/// runs validate(out); a rule that validate() breaks is reported at the line its field came from.
/// An empty document is read as an empty map when empty_ok, else refused.
template <typename T, typename Read, typename Validate>
T parse_document(const std::string& yaml_text, const std::string& source, bool empty_ok,
                 T initial, Read read, Validate validate) {
  Reader reader(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    reader.fail(e.mark, "(syntax)", e.msg);
  }
  std::set<std::size_t> seen;
  reader.expect_unique_keys(root, "", seen);
  T out = std::move(initial);
  if (root.IsNull() && empty_ok) {
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) {
    reader.fail(root.Mark(), "(top level)", "expected a map of keys");
  }
  read(reader, root, out);
  try {
    validate(out);
  } catch (const ConfigError& e) {
    reader.fail_config(e);
  }
  return out;
}

/// The whole text of a file. @throws FileError "<path>: cannot open the <what> for reading".
inline std::string read_text_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) {
    throw FileError(path + ": cannot open the " + what + " for reading");
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace omni::config::detail
