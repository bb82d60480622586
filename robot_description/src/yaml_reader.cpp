#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mtrf::robot::detail {

std::string join(const std::string& path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return path + "." + std::string(key);
}

std::string at_index(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string value_text(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Sequence: return "<sequence of " + std::to_string(node.size()) + ">";
    case YAML::NodeType::Map: return "<map>";
    case YAML::NodeType::Scalar: {
      double unused = 0.0;
      const bool plain = node.Tag() != "!";
      if (plain && YAML::convert<double>::decode(node, unused)) return node.Scalar();
      return "'" + node.Scalar() + "'";
    }
    case YAML::NodeType::Undefined: break;
  }
  return "<undefined>";
}

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

namespace {

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return -1;
  return node.Mark().line;
}

std::string line_suffix(int line0) {
  if (line0 < 0) return "";
  return " (line " + std::to_string(line0 + 1) + ")";
}

std::string shown_path(const std::string& path) {
  return path.empty() ? "(top level)" : path;
}

}  // namespace

void Reader::add(const YAML::Node& at, const std::string& path, std::string text) {
  int line0 = line_of(at);
  if (at.IsDefined() && at.IsNull()) {
    const auto it = null_value_lines_.find(path);
    if (it != null_value_lines_.end()) line0 = it->second;
  }
  errors_.push_back({line0, std::move(text) + line_suffix(line0)});
}

void Reader::fail(const YAML::Node& at, const std::string& path, const std::string& rule) {
  fail_value(at, path, value_text(at), rule);
}

void Reader::fail_value(const YAML::Node& at, const std::string& path, const std::string& value,
                        const std::string& rule) {
  add(at, path, source_ + ": " + shown_path(path) + " = " + value + ": " + rule);
}

void Reader::fail_key(const YAML::Node& at, const std::string& path, const std::string& rule) {
  add(at, path, source_ + ": " + shown_path(path) + ": " + rule);
}

void Reader::fail_at(int line0, int column0, const std::string& what) {
  // append() rather than operator+ on temporaries: GCC 12 reports a false -Wrestrict there.
  std::string where = source_;
  if (line0 >= 0) {
    where.append(":").append(std::to_string(line0 + 1));
    if (column0 >= 0) where.append(":").append(std::to_string(column0 + 1));
  }
  where.append(": ").append(what);
  errors_.push_back({line0, std::move(where)});
}

std::vector<std::string> Reader::take_errors() {
  std::stable_sort(errors_.begin(), errors_.end(),
                   [](const Entry& a, const Entry& b) { return a.line0 < b.line0; });
  std::vector<std::string> out;
  out.reserve(errors_.size());
  for (Entry& e : errors_) out.push_back(std::move(e.text));
  errors_.clear();
  return out;
}

bool Reader::expect_map(const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) return true;
  fail(node, path, "expected a map");
  return false;
}

bool Reader::expect_sequence(const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) return true;
  fail(node, path, "expected a sequence");
  return false;
}

void Reader::check_keys(const YAML::Node& map, const std::string& path,
                        std::initializer_list<std::string_view> known) {
  std::vector<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key_node = it->first;
    if (!key_node.IsScalar()) {
      fail(key_node, path, "keys must be plain names");
      continue;
    }
    const std::string& key = key_node.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      fail_key(key_node, join(path, key), "duplicate key");
      continue;
    }
    seen.push_back(key);
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string rule = "unknown key";
    int best = 3;  // suggest only names at most 2 edits away
    for (const std::string_view candidate : known) {
      const int d = edit_distance(key, candidate);
      if (d < best) {
        best = d;
        rule = "unknown key (did you mean '" + std::string(candidate) + "'?)";
      }
    }
    fail_key(key_node, join(path, key), rule);
  }
}

std::optional<YAML::Node> Reader::child(const YAML::Node& map, const std::string& path,
                                        std::string_view key, bool required) {
  const YAML::Node value = map[std::string(key)];
  if (value.IsDefined()) {
    if (value.IsNull()) {
      for (auto it = map.begin(); it != map.end(); ++it) {
        if (it->first.IsScalar() && it->first.Scalar() == key) {
          null_value_lines_[join(path, key)] = it->first.Mark().line;
          break;
        }
      }
    }
    return value;
  }
  if (required) fail_key(map, join(path, key), "missing key");
  return std::nullopt;
}

std::optional<double> Reader::number(const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    fail(node, path, "expected a number");
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    fail(node, path, "must be finite");
    return std::nullopt;
  }
  return value;
}

std::optional<std::int64_t> Reader::integer(const YAML::Node& node, const std::string& path) {
  std::int64_t value = 0;
  if (!node.IsScalar() || !YAML::convert<std::int64_t>::decode(node, value)) {
    fail(node, path, "expected an integer");
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> Reader::string(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) {
    fail(node, path, "expected a string");
    return std::nullopt;
  }
  return node.Scalar();
}

std::optional<double> Reader::number_at(const YAML::Node& map, const std::string& path,
                                        std::string_view key, bool required) {
  const auto node = child(map, path, key, required);
  if (!node) return std::nullopt;
  return number(*node, join(path, key));
}

std::optional<std::int64_t> Reader::integer_at(const YAML::Node& map, const std::string& path,
                                               std::string_view key, bool required) {
  const auto node = child(map, path, key, required);
  if (!node) return std::nullopt;
  return integer(*node, join(path, key));
}

std::optional<std::string> Reader::string_at(const YAML::Node& map, const std::string& path,
                                             std::string_view key, bool required) {
  const auto node = child(map, path, key, required);
  if (!node) return std::nullopt;
  return string(*node, join(path, key));
}

}  // namespace mtrf::robot::detail
