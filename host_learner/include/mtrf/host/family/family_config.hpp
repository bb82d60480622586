#pragma once
// One task family's YAML file (host_learner/config/families/<family>.yaml), read through typed
// getters that never throw: each problem is collected as
//   "<file>: <key.path> = <value>: <rule> (line n)"
// (the style of robot_description's ConfigError) and finish() throws one FamilyError listing all
// of them, so a user fixes the whole file in one pass. Keys are dotted paths into nested maps
// ("tasks.lift.goal_z_m"). Every value read is also recorded, in read order, so that
// constants_json() is exactly the set of constants the family uses (graph/reward --states print
// it).
//
// A getter that fails returns a harmless placeholder (the range's lower end, zeros, ""), so the
// caller can go on reading; the placeholder is never used because finish() throws.
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mtrf::host {

class FamilyConfig {
 public:
  // Reads and parses the file; a missing file or a YAML syntax error throws FamilyError at once
  // ("<file>:<line>:<column>: YAML syntax error: ...").
  explicit FamilyConfig(const std::string& path);
  // Same from YAML text; source_name stands for the file in messages.
  static FamilyConfig from_string(const std::string& text, const std::string& source_name);
  ~FamilyConfig();
  FamilyConfig(FamilyConfig&&) noexcept;
  FamilyConfig& operator=(FamilyConfig&&) noexcept;

  const std::string& source() const { return source_; }

  // True when the key exists (and is not null).
  bool has(const std::string& key) const;
  // A number in [lo, hi].
  double number(const std::string& key, double lo, double hi);
  // An integer in [lo, hi].
  long integer(const std::string& key, long lo, long hi);
  // A sequence of exactly n numbers.
  std::vector<double> numbers(const std::string& key, std::size_t n);
  // Same, each in [lo, hi].
  std::vector<double> numbers(const std::string& key, std::size_t n, double lo, double hi);
  // An interval [min, max]: two numbers, each in [lo, hi], with min < max.
  std::array<double, 2> interval(const std::string& key, double lo, double hi);
  // A non-empty string.
  std::string text(const std::string& key);
  // A sequence of non-empty strings (may be empty: []).
  std::vector<std::string> texts(const std::string& key);
  // The keys of the map at `key`, in file order ("" = the top level).
  std::vector<std::string> keys(const std::string& key);

  // Reports each key of the map at `key` that is not in `known` (a typo such as "sucess_m").
  void check_keys(const std::string& key, const std::vector<std::string>& known);
  // Records a rule the family checks itself (e.g. box_lo <= box_hi); value as the user reads it.
  void fail(const std::string& key, const std::string& value, const std::string& rule);

  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  // Throws FamilyError with every collected error (one per line) unless there is none.
  void finish() const;

  // Every value read so far, nested by key path: {"tasks": {"lift": {"goal_z_m": 0.1}}, ...}.
  std::string constants_json() const;

 private:
  struct Impl;
  FamilyConfig(std::unique_ptr<Impl> impl, std::string source);
  void record(const std::string& key, std::string json);

  std::unique_ptr<Impl> impl_;
  std::string source_;
  std::vector<std::string> errors_;
  std::vector<std::pair<std::string, std::string>> read_;  // dotted key -> JSON value
};

// Shortest text that reads back as the same double ("0.1", "3", "1e-06"); JSON-safe for finite
// values.
std::string json_number(double value);
// A JSON string literal with quotes and escapes.
std::string json_string(const std::string& text);

}  // namespace mtrf::host
