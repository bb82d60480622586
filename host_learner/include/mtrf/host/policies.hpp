#pragma once
// The learned policies of a run: per slot (schedule.hpp) one SAC learner with its durable replay
// buffer in the run folder and, for novelty slots, the RND novelty model (rnd.hpp).
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "mtrf/host/rnd.hpp"
#include "mtrf/host/run_folder.hpp"
#include "mtrf/host/schedule.hpp"
#include "mtrf/sac/sac_config.hpp"
#include "mtrf/sac/sac_learner.hpp"

namespace mtrf::host {

class Policies {
 public:
  // `sac` has the family's obs_dim/act_dim; each slot gets its own seed derived from sac.seed.
  Policies(const Schedule& schedule, const RunFolder& folder, sac::SacConfig sac, RndConfig rnd);

  int size() const { return static_cast<int>(learners_.size()); }
  sac::SacLearner& learner(int slot) { return *learners_[static_cast<std::size_t>(slot)]; }
  Rnd* rnd(int slot) { return rnds_[static_cast<std::size_t>(slot)].get(); }

  // One predictor step of a novelty slot's RND on a minibatch of its replay buffer.
  void train_rnd(int slot);

  // Stores one learnable transition (features f -> f_next, policy output a) of a phase of slot
  // `acting`: in its own buffer with `reward`. With `share` (TrainOptions::share_data) also in
  // every other slot that learns from a family task reward (not novelty), with that task's
  // reward of `next_state` and the acting output re-expressed as its own
  // (TaskFamily::relabel_action; a slot that cannot command what was done does not get it). The
  // slots that stored it, whose learners now owe updates, are appended to `stored` in slot order.
  void store(const TaskFamily& family, int acting, std::span<const float> f,
             std::span<const float> a, double reward, const TaskState& next_state,
             std::span<const float> f_next, bool share, std::vector<int>& stored);

  void save(const std::filesystem::path& checkpoint) const;
  void load(const std::filesystem::path& checkpoint);

 private:
  std::vector<PolicySlot> slots_;
  std::vector<std::unique_ptr<sac::SacLearner>> learners_;
  std::vector<std::unique_ptr<Rnd>> rnds_;
  int rnd_batch_ = 256;
  sac::Rng rnd_rng_;
  sac::TransitionBatch rnd_batch_buffer_;
  std::vector<float> relabelled_;  // store(): the acting output as another slot's
};

}  // namespace mtrf::host
