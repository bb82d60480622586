#pragma once
// Test helper: a copy of a repository robot description with some YAML lines replaced, for the
// realtime tests that must not trip on this VM's scheduling stalls.

#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace mtrf::testing {

using Replacement = std::pair<const char*, const char*>;

// <root>/config/robots/<name> with every `from` replaced by its `to`, written to
// <dir>/config/robots/<name> with <dir>/models linked to <root>/models (the description's model
// paths stay valid). Returns "" when a `from` is not in the file (the repository's file changed:
// the caller fails and says so).
inline std::string robot_file_with(const std::string& root, const std::filesystem::path& dir,
                                   const std::string& name,
                                   const std::vector<Replacement>& replacements) {
  std::ostringstream buffer;
  buffer << std::ifstream(root + "/config/robots/" + name).rdbuf();
  std::string text = buffer.str();
  for (const auto& [from, to] : replacements) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) return "";
    text.replace(at, std::strlen(from), to);
  }
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "config" / "robots");
  std::filesystem::create_symlink(root + "/models", dir / "models");
  const std::filesystem::path out = dir / "config" / "robots" / name;
  std::ofstream(out) << text;
  return out.string();
}

// dhand_sawyer.yaml with the controller's timing watchdogs widened (reply_missing_cycles 5 -> 200,
// overrun_consecutive_max 20 -> 200, overrun_single_max_periods 5 -> 200), plus `also`. This VM
// has no PREEMPT_RT and its two vCPUs are shared: cyclictest (-m -p80 -i1000) measures wake-ups
// up to 17-22 ms late at times (and a realtime test alone on the machine still met a FAULT with
// 60-period rules once), which trips the default rules (one overrun > 5 periods, 5 missing
// replies) with FAULT, as it should on a robot. That reaction is tested in sim_faults_test; a
// realtime test of something else widens them so they do not hide what it is about. Limits,
// gate and authentication stay as they are.
inline std::string robot_file_with_wide_timing(const std::string& root,
                                               const std::filesystem::path& dir,
                                               std::initializer_list<Replacement> also = {}) {
  std::vector<Replacement> replacements = {
      {"reply_missing_cycles: 5", "reply_missing_cycles: 200"},
      {"overrun_consecutive_max: 20", "overrun_consecutive_max: 200"},
      {"overrun_single_max_periods: 5", "overrun_single_max_periods: 200"}};
  replacements.insert(replacements.end(), also.begin(), also.end());
  return robot_file_with(root, dir, "dhand_sawyer.yaml", replacements);
}

}  // namespace mtrf::testing
