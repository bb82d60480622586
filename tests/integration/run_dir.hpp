#pragma once
// Test helpers for training run folders: a fresh folder per test, and the transitions committed
// to a pincer run's replay files (counted with no host running).
#include <cstdint>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "mtrf/host/task_family.hpp"
#include "mtrf/sac/replay_buffer.hpp"

namespace mtrf::testing {

inline std::filesystem::path fresh_run_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mtrf_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Sum of the replay sizes of every pincer task in `run` (files opened with the run's capacity).
inline std::int64_t committed_transitions(const std::filesystem::path& run, std::int64_t capacity) {
  const auto f = host::make_family("pincer_arm",
                                   std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families");
  std::int64_t n = 0;
  for (int t = 0; t < f->num_tasks(); ++t) {
    const std::filesystem::path p = run / (f->task_name(t) + ".replay");
    if (std::filesystem::exists(p))
      n += sac::ReplayBuffer::open_file(p.string(), f->obs_dim(), f->act_dim(), capacity).size();
  }
  return n;
}

}  // namespace mtrf::testing
