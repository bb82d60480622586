#include "mtrf/host/run_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace mtrf::host {
namespace fs = std::filesystem;
namespace {

void sync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

std::string json_list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
  return s + "]";
}

}  // namespace

void durable_write(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw RunFolderError("cannot create '" + tmp.string() + "': " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const bool ok = done == text.size() && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw RunFolderError("cannot write '" + path.string() + "': " + std::strerror(ok ? errno : err));
  }
  sync_dir(path.parent_path());
}

RunFolder::RunFolder(fs::path dir) : dir_(std::move(dir)) {
  fs::create_directories(dir_ / "checkpoints");
}

fs::path RunFolder::replay_path(const std::string& slot) const { return dir_ / (slot + ".replay"); }

void RunFolder::init_or_check(const RunConfig& c) {
  check_config(c);
  // The family's constants: a YAML edited between a run's start and its resume would change
  // its rewards or actions without a trace. Run folders from before family.json get one.
  const fs::path family = dir_ / "family.json";
  const std::string constants = c.family_constants_json + "\n";
  if (!fs::exists(family)) {
    durable_write(family, constants);
    return;
  }
  std::ifstream in(family);
  std::ostringstream have;
  have << in.rdbuf();
  if (have.str() != constants) {
    throw RunFolderError(family.string() + ": the family's constants differ from those this run " +
                         "started with (host_learner/config/families/" + c.family +
                         ".yaml edited?): resuming with other constants is refused (use a new "
                         "--run-dir, or restore the YAML)");
  }
}

void RunFolder::check_config(const RunConfig& c) {
  const fs::path path = dir_ / "config.json";
  if (!fs::exists(path)) {
    std::ostringstream o;
    o << "{\"family\": \"" << c.family << "\", \"method\": \"" << c.method
      << "\", \"seed\": " << c.seed << ", \"robots\": " << json_list(c.robots)
      << ", \"phase_steps\": " << c.phase_steps << ", \"slots\": " << json_list(c.slots) << "}\n";
    durable_write(path, o.str());
    return;
  }
  YAML::Node n;
  try {
    n = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw RunFolderError(path.string() + ": unreadable: " + e.what());
  }
  // Scalars compare as text, lists element by element (flow or block style alike).
  auto text = [](const YAML::Node& v) {
    if (!v) return std::string("(missing)");
    if (!v.IsSequence()) return v.as<std::string>();
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i].as<std::string>();
    return s + "]";
  };
  auto check = [&](const char* key, const YAML::Node& want) {
    const std::string have = text(n[key]);
    if (have != text(want)) {
      throw RunFolderError(path.string() + ": " + key + " = " + have +
                           ": this run folder was made for it; resuming with " + key + " = " +
                           text(want) + " is refused (use a new --run-dir)");
    }
  };
  check("family", YAML::Node(c.family));
  check("method", YAML::Node(c.method));
  check("robots", YAML::Node(c.robots));
  check("phase_steps", YAML::Node(c.phase_steps));
  check("slots", YAML::Node(c.slots));
}

std::optional<fs::path> RunFolder::latest_checkpoint() const {
  const fs::path latest = dir_ / "checkpoints" / "LATEST";
  std::FILE* f = std::fopen(latest.c_str(), "r");
  if (f == nullptr) return std::nullopt;
  char name[256] = {};
  const bool ok = std::fgets(name, sizeof name, f) != nullptr;
  std::fclose(f);
  std::string s = ok ? name : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const fs::path folder = dir_ / "checkpoints" / s;
  if (s.empty() || !fs::exists(folder / "state.yaml"))
    throw RunFolderError(latest.string() + " names '" + s + "', which is not a complete checkpoint");
  return folder;
}

fs::path RunFolder::begin_checkpoint(std::int64_t env_steps) const {
  char name[32];
  std::snprintf(name, sizeof name, "step-%012lld", static_cast<long long>(env_steps));
  const fs::path folder = dir_ / "checkpoints" / name;
  fs::remove_all(folder);  // a leftover of an interrupted attempt at the same step
  fs::create_directories(folder);
  return folder;
}

void RunFolder::commit_checkpoint(const fs::path& folder, const RunState& s) const {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "env_steps" << YAML::Value << s.env_steps << YAML::Key
    << "phases" << YAML::Value << s.phases << YAML::Key << "resets_used" << YAML::Value
    << s.resets_used << YAML::Key << "reconnects" << YAML::Value << s.reconnects << YAML::Key
    << "learned_transitions" << YAML::Value << s.learned_transitions
    << YAML::Key << "skipped_transitions" << YAML::Value << s.skipped_transitions << YAML::Key
    << "attempts" << YAML::Value << s.attempts << YAML::Key << "successes" << YAML::Value
    << s.successes << YAML::Key << "robot_slot" << YAML::Value << s.robot_slot << YAML::EndMap;
  durable_write(folder / "state.yaml", std::string(e.c_str()) + "\n");
  sync_dir(folder);
  durable_write(dir_ / "checkpoints" / "LATEST", folder.filename().string() + "\n");
  // Keep the two newest complete checkpoints.
  std::vector<fs::path> all;
  for (const auto& entry : fs::directory_iterator(dir_ / "checkpoints"))
    if (entry.is_directory()) all.push_back(entry.path());
  std::sort(all.begin(), all.end());
  const auto keep_from = all.size() > 2 ? all.size() - 2 : 0;
  for (std::size_t i = 0; i < keep_from; ++i)
    if (all[i] != folder) fs::remove_all(all[i]);
}

RunState RunFolder::load_state(const fs::path& checkpoint) {
  const fs::path path = checkpoint / "state.yaml";
  try {
    const YAML::Node n = YAML::LoadFile(path.string());
    RunState s;
    s.env_steps = n["env_steps"].as<std::int64_t>();
    s.phases = n["phases"].as<std::int64_t>();
    s.resets_used = n["resets_used"].as<std::int64_t>();
    s.reconnects = n["reconnects"].as<std::int64_t>(0);
    s.learned_transitions = n["learned_transitions"].as<std::int64_t>();
    s.skipped_transitions = n["skipped_transitions"].as<std::int64_t>();
    s.attempts = n["attempts"].as<std::map<std::string, std::int64_t>>();
    s.successes = n["successes"].as<std::map<std::string, std::int64_t>>();
    s.robot_slot = n["robot_slot"].as<std::map<std::string, std::string>>();
    return s;
  } catch (const YAML::Exception& e) {
    throw RunFolderError(path.string() + ": " + e.what());
  }
}

}  // namespace mtrf::host
