#include "mtrf/host/policies.hpp"

namespace mtrf::host {

Policies::Policies(const Schedule& schedule, const RunFolder& folder, sac::SacConfig sac,
                   RndConfig rnd)
    : slots_(schedule.slots()), rnd_batch_(rnd.batch_size), rnd_rng_(sac.seed ^ 0x7e57'0001ULL) {
  sac.validate();
  rnd.validate();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    sac::SacConfig c = sac;
    c.seed = sac.seed * 1000 + i;  // independent streams per policy, fixed by the run's seed
    learners_.push_back(std::make_unique<sac::SacLearner>(
        c, sac::ReplayBuffer::open_file(folder.replay_path(slots_[i].name).string(), c.obs_dim,
                                        c.act_dim, c.replay_capacity)));
    rnds_.push_back(slots_[i].novelty ? std::make_unique<Rnd>(c.obs_dim, rnd, c.seed ^ 0x4e44ULL)
                                      : nullptr);
  }
}

void Policies::train_rnd(int slot) {
  auto& replay = learner(slot).replay();
  Rnd* r = rnd(slot);
  if (r == nullptr || replay.size() == 0) return;
  replay.sample(rnd_batch_, rnd_rng_, rnd_batch_buffer_);
  r->update(rnd_batch_buffer_.next_obs);
}

void Policies::store(const TaskFamily& family, int acting, std::span<const float> f,
                     std::span<const float> a, double reward, const TaskState& next_state,
                     std::span<const float> f_next, bool share, std::vector<int>& stored) {
  const PolicySlot& from = slots_[static_cast<std::size_t>(acting)];
  relabelled_.resize(a.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const int slot = static_cast<int>(i);
    const PolicySlot& to = slots_[i];
    if (slot == acting) {
      learner(slot).store(f, a, static_cast<float>(reward), f_next, false);
    } else if (share && !to.novelty &&
               family.relabel_action(from.action_task, a, to.action_task, relabelled_)) {
      learner(slot).store(f, relabelled_,
                          static_cast<float>(family.reward(to.reward_task, next_state)), f_next,
                          false);
    } else {
      continue;
    }
    stored.push_back(slot);
  }
}

void Policies::save(const std::filesystem::path& checkpoint) const {
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    learners_[i]->save((checkpoint / (slots_[i].name + ".agent")).string());
    if (rnds_[i]) rnds_[i]->save((checkpoint / (slots_[i].name + ".rnd")).string());
  }
}

void Policies::load(const std::filesystem::path& checkpoint) {
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    learners_[i]->load((checkpoint / (slots_[i].name + ".agent")).string());
    if (rnds_[i]) rnds_[i]->load((checkpoint / (slots_[i].name + ".rnd")).string());
  }
}

}  // namespace mtrf::host
