// Private to robot_description: typed, error-collecting access to a yaml-cpp document. Every
// accessor reports what is wrong (missing key, wrong type, unknown key) to the Reader and returns
// std::nullopt instead of throwing, so the loader can go on and report every problem at once.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace mtrf::robot::detail {

// "a.b" from ("a", "b"); "b" from ("", "b").
std::string join(const std::string& path, std::string_view key);
// "a[3]" from ("a", 3).
std::string at_index(const std::string& path, std::size_t index);
// A computed number for a rule text, e.g. "1.5" (6 significant digits).
std::string format_number(double value);
// A node as the user wrote it: numbers bare, other scalars in single quotes, "null", "<map>", ...
std::string value_text(const YAML::Node& node);
// Edit distance (optimal string alignment: a swap of two neighbours costs 1).
int edit_distance(std::string_view a, std::string_view b);

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  // "<source>: <path> = <value>: <rule> (line n)".
  void fail(const YAML::Node& at, const std::string& path, const std::string& rule);
  // Same with an explicit value text.
  void fail_value(const YAML::Node& at, const std::string& path, const std::string& value,
                  const std::string& rule);
  // "<source>: <path>: <rule> (line n)", for problems with a key rather than a value.
  void fail_key(const YAML::Node& at, const std::string& path, const std::string& rule);
  // "<source>:<line>:<column>: <what>" (line/column 1-based), for errors without a key path.
  void fail_at(int line0, int column0, const std::string& what);

  bool ok() const { return errors_.empty(); }
  // All messages, ordered by line in the file (stable), then cleared.
  std::vector<std::string> take_errors();

  // Reports "expected a map" / "expected a sequence" and returns false when node is not one.
  bool expect_map(const YAML::Node& node, const std::string& path);
  bool expect_sequence(const YAML::Node& node, const std::string& path);
  // Reports every key of map not in known (with a suggestion when one is close) and every key
  // that appears twice.
  void check_keys(const YAML::Node& map, const std::string& path,
                  std::initializer_list<std::string_view> known);
  // The value of map[key]; std::nullopt (and "missing key" when required) when absent.
  std::optional<YAML::Node> child(const YAML::Node& map, const std::string& path,
                                  std::string_view key, bool required = true);

  // Scalar conversions; each reports the wrong type and returns std::nullopt.
  std::optional<double> number(const YAML::Node& node, const std::string& path);
  std::optional<std::int64_t> integer(const YAML::Node& node, const std::string& path);
  std::optional<std::string> string(const YAML::Node& node, const std::string& path);

  // Shorthands: child() then the conversion. path is the map's path.
  std::optional<double> number_at(const YAML::Node& map, const std::string& path,
                                  std::string_view key, bool required = true);
  std::optional<std::int64_t> integer_at(const YAML::Node& map, const std::string& path,
                                         std::string_view key, bool required = true);
  std::optional<std::string> string_at(const YAML::Node& map, const std::string& path,
                                       std::string_view key, bool required = true);

 private:
  struct Entry {
    int line0;  // 0-based; -1 when unknown
    std::string text;
  };
  void add(const YAML::Node& at, const std::string& path, std::string text);

  std::string source_;
  std::vector<Entry> errors_;
  // Lines (0-based) of keys with an empty value: yaml-cpp marks a null value at the next token.
  std::unordered_map<std::string, int> null_value_lines_;
};

}  // namespace mtrf::robot::detail
