#pragma once
// A training run's folder (issue 7):
//   config.json                  what the run is (family, method, seed, robots, phase length);
//                                a resumed run must match it
//   family.json                  every constant the family uses (TaskFamily::constants_json());
//                                a resumed run must match it too
//   <slot>.replay                one durable replay buffer per policy (mmap, survives SIGKILL)
//   checkpoints/step-<N>/        <slot>.agent (+ <slot>.rnd) and state.yaml, all of step N
//   checkpoints/LATEST           the name of the newest complete checkpoint folder
//   metrics.jsonl, plots/, lcm.log.*
// A checkpoint is written into a fresh folder, synced, and only then named in LATEST (atomic
// rename), so a crash or a full disk while checkpointing leaves the previous one valid. The two
// newest checkpoints are kept.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mtrf::host {

class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunConfig {
  std::string family, method;
  std::uint64_t seed = 1;
  std::vector<std::string> robots;
  int phase_steps = 100;
  std::vector<std::string> slots;
  std::string family_constants_json;  // TaskFamily::constants_json()
};

// Counters that survive restarts (saved in every checkpoint).
struct RunState {
  std::int64_t env_steps = 0;  // policy steps of all robots since the run started
  std::int64_t phases = 0;
  std::int64_t resets_used = 0;  // simulator or scripted resets used by training: stays 0
  std::int64_t reconnects = 0;   // new sessions after a silent controller or an ended session
  std::int64_t learned_transitions = 0;
  std::int64_t skipped_transitions = 0;  // not learned from: invalid object pose or not RUNNING
  std::map<std::string, std::int64_t> attempts, successes;  // per slot
  std::map<std::string, std::string> robot_slot;            // robot id -> slot running
};

class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path dir);

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path replay_path(const std::string& slot) const;
  std::filesystem::path metrics_path() const { return dir_ / "metrics.jsonl"; }

  // Writes config.json and family.json for a new run, or checks that existing ones match `c` (a
  // resumed run cannot change family, method, robots, phase length, slots or the family's
  // constants: RunFolderError naming the key or the file).
  void init_or_check(const RunConfig& c);

  // The newest complete checkpoint folder, if any.
  std::optional<std::filesystem::path> latest_checkpoint() const;
  // A fresh folder for the checkpoint of `env_steps` (fill it, then commit_checkpoint()).
  std::filesystem::path begin_checkpoint(std::int64_t env_steps) const;
  // Writes state.yaml into `folder`, syncs it and makes it LATEST; prunes older checkpoints.
  void commit_checkpoint(const std::filesystem::path& folder, const RunState& state) const;
  static RunState load_state(const std::filesystem::path& checkpoint);

 private:
  void check_config(const RunConfig& c);
  std::filesystem::path dir_;
};

// Writes `text` to `path` through a synced temporary file and an atomic rename.
void durable_write(const std::filesystem::path& path, const std::string& text);

}  // namespace mtrf::host
