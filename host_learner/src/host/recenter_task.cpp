#include "mtrf/host/recenter_task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mtrf::host {
namespace {

// q_out = exp(w) * q (w: rotation vector in the world frame), (w, x, y, z).
void rotate(const double (&q)[4], const double w[3], double (&out)[4]) {
  const double angle = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  double dq[4] = {1, 0, 0, 0};
  if (angle > 1e-12) {
    const double s = std::sin(angle / 2) / angle;
    dq[0] = std::cos(angle / 2);
    dq[1] = w[0] * s;
    dq[2] = w[1] * s;
    dq[3] = w[2] * s;
  }
  out[0] = dq[0] * q[0] - dq[1] * q[1] - dq[2] * q[2] - dq[3] * q[3];
  out[1] = dq[0] * q[1] + dq[1] * q[0] + dq[2] * q[3] - dq[3] * q[2];
  out[2] = dq[0] * q[2] - dq[1] * q[3] + dq[2] * q[0] + dq[3] * q[1];
  out[3] = dq[0] * q[3] + dq[1] * q[2] - dq[2] * q[1] + dq[3] * q[0];
  const double n = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
  for (double& c : out) c /= n;
}

}  // namespace

RecenterTask::RecenterTask(const msg::Layout& layout, RecenterTaskConfig config)
    : layout_(layout), config_(config) {
  if (layout.n_joints != 23 || layout.n_hand_joints != 16) {
    throw std::invalid_argument(
        "RecenterTask: needs the 23-joint hand-arm robot (16 hand joints), got " +
        std::to_string(layout.n_joints) + " / " + std::to_string(layout.n_hand_joints));
  }
  for (int j = layout.n_joints - layout.n_hand_joints; j < layout.n_joints; ++j)
    hand_joints_.push_back(j);
}

void RecenterTask::features(const observation_t& obs, std::span<float> out) const {
  if (out.size() != kObsDim) throw std::invalid_argument("RecenterTask::features: wrong size");
  std::size_t k = 0;
  for (double q : obs.q) out[k++] = static_cast<float>(q);
  for (double p : obs.ee_pos) out[k++] = static_cast<float>(p);
  for (double c : obs.ee_quat) out[k++] = static_cast<float>(c);
  for (double p : obs.object_pos) out[k++] = static_cast<float>(p);
  for (double c : obs.object_quat) out[k++] = static_cast<float>(c);
  out[k++] = static_cast<float>(obs.object_pos[0] - config_.target_xy_m[0]);
  out[k++] = static_cast<float>(obs.object_pos[1] - config_.target_xy_m[1]);
  out[k++] = static_cast<float>(obs.object_pos[2]);
  out[k++] = obs.object_valid != 0 ? 1.0F : 0.0F;
}

action_t RecenterTask::action(const observation_t& obs, std::span<const float> a) const {
  if (a.size() != kActDim) throw std::invalid_argument("RecenterTask::action: wrong size");
  auto clip = [](float v) { return std::clamp(static_cast<double>(v), -1.0, 1.0); };
  action_t out = msg::make_action(layout_);
  for (std::size_t h = 0; h < hand_joints_.size(); ++h) {
    out.hand_q_target[h] =
        obs.q[static_cast<std::size_t>(hand_joints_[h])] + config_.max_hand_delta_rad * clip(a[h]);
  }
  for (int i = 0; i < 3; ++i)
    out.ee_pos_target[i] =
        obs.ee_pos[i] + config_.max_ee_delta_m * clip(a[16 + static_cast<std::size_t>(i)]);
  const double w[3] = {config_.max_ee_rotation_rad * clip(a[19]),
                       config_.max_ee_rotation_rad * clip(a[20]),
                       config_.max_ee_rotation_rad * clip(a[21])};
  rotate(obs.ee_quat, w, out.ee_quat_target);
  return out;
}

double RecenterTask::reward(const observation_t& obs) const {
  const double dx = obs.object_pos[0] - config_.target_xy_m[0];
  const double dy = obs.object_pos[1] - config_.target_xy_m[1];
  const double reach = std::sqrt(std::pow(obs.ee_pos[0] - obs.object_pos[0], 2) +
                                 std::pow(obs.ee_pos[1] - obs.object_pos[1], 2) +
                                 std::pow(obs.ee_pos[2] - obs.object_pos[2], 2));
  return -std::hypot(dx, dy) - config_.reach_weight * reach;
}

bool RecenterTask::success(const observation_t& obs) const {
  return obs.object_valid != 0 &&
         std::hypot(obs.object_pos[0] - config_.target_xy_m[0],
                    obs.object_pos[1] - config_.target_xy_m[1]) < config_.success_radius_m;
}

}  // namespace mtrf::host
