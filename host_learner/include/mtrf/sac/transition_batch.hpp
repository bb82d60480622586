#pragma once
// A minibatch of transitions, one column per sample (tensor.hpp).
#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

struct TransitionBatch {
  Matrix obs;        // obs_dim x batch
  Matrix action;     // act_dim x batch, in [-1, 1]
  RowVector reward;  // 1 x batch
  Matrix next_obs;   // obs_dim x batch
  RowVector done;    // 1 x batch: 1 where next_obs is terminal (no bootstrap), else 0

  void resize(int obs_dim, int act_dim, int batch) {
    obs.resize(obs_dim, batch);
    action.resize(act_dim, batch);
    reward.resize(batch);
    next_obs.resize(obs_dim, batch);
    done.resize(batch);
  }
  int size() const { return static_cast<int>(obs.cols()); }
};

}  // namespace mtrf::sac
