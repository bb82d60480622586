#include "mtrf/host/family/hand_arm_family.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mtrf::host {

const std::vector<std::string>& HandArmFamily::action_group_names() {
  static const std::vector<std::string> names = {"arm", "finger_ff", "finger_mf", "finger_rf",
                                                 "finger_th"};
  return names;
}

std::array<double, 3> quat_to_euler_xyz(const double (&q)[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  // Rotation matrix entries R = Rz(c) Ry(b) Rx(a): a = atan2(R21, R22), b = asin(-R20),
  // c = atan2(R10, R00).
  const double r00 = 1 - 2 * (y * y + z * z);
  const double r10 = 2 * (x * y + w * z);
  const double r20 = 2 * (x * z - w * y);
  const double r21 = 2 * (y * z + w * x);
  const double r22 = 1 - 2 * (x * x + y * y);
  return {std::atan2(r21, r22), std::asin(std::clamp(-r20, -1.0, 1.0)), std::atan2(r10, r00)};
}

void rotate_quat_world(const double (&q)[4], const double (&w)[3], double (&out)[4]) {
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

double wrist_roll_rad(const double (&q)[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  // Palm normal = first column of R_WE (the palm frame's x axis, docs/models.md).
  const double normal_y = 2 * (x * y + w * z);
  const double normal_z = 2 * (x * z - w * y);
  return std::atan2(normal_y, -normal_z);
}

double wrap_angle(double a_minus_b) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double r = std::fmod(a_minus_b + std::numbers::pi, kTwoPi);
  if (r < 0) r += kTwoPi;
  r -= std::numbers::pi;
  return r == -std::numbers::pi ? std::numbers::pi : r;
}

int32_t read_enable_mask(FamilyConfig& config, const std::string& task,
                         const std::vector<std::string>& group_names) {
  const std::string key = "tasks." + task + ".enable";
  int32_t mask = 0;
  for (const std::string& g : config.texts(key)) {
    const auto it = std::find(group_names.begin(), group_names.end(), g);
    if (it == group_names.end()) {
      std::string known;
      for (const std::string& n : group_names) known += (known.empty() ? "" : ", ") + n;
      config.fail(key, "'" + g + "'", "not an action group of the robot (" + known + ")");
      continue;
    }
    mask |= int32_t{1} << (it - group_names.begin());
  }
  return mask;
}

ActionBox read_action_box(FamilyConfig& config, const std::string& task, std::size_t n,
                          const std::vector<std::string>& group_names) {
  ActionBox box;
  const std::string prefix = "tasks." + task + ".";
  box.lo = config.has(prefix + "box_lo") ? config.numbers(prefix + "box_lo", n, -1.0, 1.0)
                                         : std::vector<double>(n, -1.0);
  box.hi = config.has(prefix + "box_hi") ? config.numbers(prefix + "box_hi", n, -1.0, 1.0)
                                         : std::vector<double>(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (box.lo[i] > box.hi[i]) {
      config.fail(prefix + "box_lo", json_number(box.lo[i]),
                  "box_lo[" + std::to_string(i) + "] must be <= box_hi[" + std::to_string(i) +
                      "] = " + json_number(box.hi[i]));
      break;
    }
  }
  box.enable_mask = read_enable_mask(config, task, group_names);
  return box;
}

HandArmFamily::HandArmFamily(std::string name, TaskGraph graph, FamilyConfig& config)
    : TaskFamily(std::move(name), std::move(graph)) {
  robot_file_ = config.text("robot_file");
  scene_file_ = config.text("scene_file");
  phase_steps_ = static_cast<int>(config.integer("phase_steps", 1, 100000));
  const std::vector<double> c = config.numbers("arena.center_m", 2, -5.0, 5.0);
  center_m_ = {c[0], c[1]};
  table_z_m_ = config.number("arena.table_z_m", -2.0, 2.0);
  max_hand_delta_rad_ = config.number("action.max_hand_delta_rad", 0.0, 1.0);
  max_ee_delta_m_ = config.number("action.max_ee_delta_m", 0.0, 0.1);
  max_ee_rotation_rad_ = config.number("action.max_ee_rotation_rad", 0.0, 0.5);
  for (const std::string& task : this->graph().tasks()) {
    boxes_.push_back(read_action_box(config, task, kActDim, action_group_names()));
    ArmScript script;
    const std::string key = "tasks." + task + ".scripted_arm";
    if (config.has(key)) {
      script.active = true;
      script.down_z_m = config.number(key + ".down_z_m", 0.0, 1.0);
      script.up_z_m = config.number(key + ".up_z_m", 0.0, 1.0);
      script.down_fraction = config.number(key + ".down_fraction", 0.0, 1.0);
      config.check_keys(key, {"down_z_m", "up_z_m", "down_fraction"});
      if ((boxes_.back().enable_mask & (1 << kArmGroupBit)) != 0) {
        config.fail("tasks." + task + ".enable", "[arm, ...]",
                    "a task with scripted_arm must not enable the arm for its policy");
      }
    }
    scripts_.push_back(script);
  }
}

std::vector<std::string> HandArmFamily::columns() const {
  std::vector<std::string> out = {"obj_x",     "obj_y",       "obj_z",  "obj_rot_x", "obj_rot_y",
                                  "obj_rot_z", "wrist_rot_x", "hand_x", "hand_y",    "hand_z"};
  for (int h = 0; h < kHandJoints; ++h) out.push_back("hand_q" + std::to_string(h));
  out.push_back("prev_task");
  return out;
}

std::array<double, 3> HandArmFamily::to_arena(const double (&p_world)[3]) const {
  return {p_world[0] - center_m_[0], p_world[1] - center_m_[1], p_world[2] - table_z_m_};
}

void HandArmFamily::check_joint_count(const observation_t& obs) const {
  const int expected = kArmJoints + kHandJoints;
  if (obs.n_joints != expected || obs.q.size() != static_cast<std::size_t>(expected)) {
    throw FamilyError("family '" + name() + "': observation has " + std::to_string(obs.n_joints) +
                      " joints, the robot " + robot_file_ + " has " + std::to_string(expected) +
                      " (7 arm + 16 hand): wrong robot for this family?");
  }
}

TaskState HandArmFamily::state(const observation_t& obs, const SceneBodies& /*bodies*/) const {
  check_joint_count(obs);
  TaskState s;
  s.obj_pos_m = to_arena(obs.object_pos);
  s.obj_rot_rad = quat_to_euler_xyz(obs.object_quat);
  s.hand_pos_m = to_arena(obs.ee_pos);
  s.wrist_rot_x_rad = wrist_roll_rad(obs.ee_quat);
  s.hand_q_rad.assign(obs.q.end() - kHandJoints, obs.q.end());
  s.object_valid = obs.object_valid;
  return s;
}

void HandArmFamily::features(const TaskState& s, std::span<float> out) const {
  if (out.size() != static_cast<std::size_t>(kObsDim)) {
    throw FamilyError("family '" + name() + "': features needs " + std::to_string(kObsDim) +
                      " values, got " + std::to_string(out.size()));
  }
  if (s.hand_q_rad.size() != static_cast<std::size_t>(kHandJoints)) {
    throw FamilyError("family '" + name() + "': state has " + std::to_string(s.hand_q_rad.size()) +
                      " hand joints, expected 16");
  }
  std::size_t k = 0;
  auto put = [&](double v) { out[k++] = static_cast<float>(v); };
  for (double p : s.obj_pos_m) put(p);
  for (double r : s.obj_rot_rad) put(std::sin(r));
  for (double r : s.obj_rot_rad) put(std::cos(r));
  for (double p : s.hand_pos_m) put(p);
  put(std::sin(s.wrist_rot_x_rad));
  put(std::cos(s.wrist_rot_x_rad));
  for (double q : s.hand_q_rad) put(q);
  for (int i = 0; i < 3; ++i) put(s.obj_pos_m[i] - s.hand_pos_m[i]);
}

const ActionBox& HandArmFamily::action_box(int task) const {
  if (task < 0 || task >= num_tasks()) {
    throw FamilyError("family '" + name() + "': no task " + std::to_string(task));
  }
  return boxes_[static_cast<std::size_t>(task)];
}

double HandArmFamily::scripted_z_m(const ArmScript& script, int phase_step) const {
  const double switch_step = script.down_fraction * phase_steps_;
  return phase_step < switch_step ? script.down_z_m : script.up_z_m;
}

double HandArmFamily::scripted_ee_z_target_m(const ArmScript& script, const observation_t& obs,
                                             int phase_step) const {
  const double goal_world = scripted_z_m(script, phase_step) + table_z_m_;
  return obs.ee_pos[2] + std::clamp(goal_world - obs.ee_pos[2], -max_ee_delta_m_, max_ee_delta_m_);
}

action_t HandArmFamily::action(int task, const observation_t& obs, std::span<const float> a,
                               int phase_step) const {
  check_joint_count(obs);
  const ActionBox& box = action_box(task);
  if (a.size() != static_cast<std::size_t>(kActDim)) {
    throw FamilyError("family '" + name() + "': action needs " + std::to_string(kActDim) +
                      " values, got " + std::to_string(a.size()));
  }
  std::array<double, kActDim> u{};
  scale_to_box(box, a, u);
  action_t out{};
  out.n_hand = kHandJoints;
  out.hand_q_target.assign(kHandJoints, 0.0);
  const std::size_t first_hand = obs.q.size() - kHandJoints;
  for (int h = 0; h < kHandJoints; ++h) {
    const double q = obs.q[first_hand + static_cast<std::size_t>(h)];
    const bool enabled = (box.enable_mask & (1 << hand_group_bit(h))) != 0;
    out.hand_q_target[static_cast<std::size_t>(h)] =
        enabled ? q + max_hand_delta_rad_ * u[static_cast<std::size_t>(h)] : q;
  }
  const bool arm_enabled = (box.enable_mask & (1 << kArmGroupBit)) != 0;
  const ArmScript& script = arm_script(task);
  for (int i = 0; i < 3; ++i) {
    out.ee_pos_target[i] =
        obs.ee_pos[i] + (arm_enabled ? max_ee_delta_m_ * u[16 + static_cast<std::size_t>(i)] : 0.0);
  }
  double w[3] = {0, 0, 0};
  if (arm_enabled) {
    for (int i = 0; i < 3; ++i) w[i] = max_ee_rotation_rad_ * u[19 + static_cast<std::size_t>(i)];
  }
  rotate_quat_world(obs.ee_quat, w, out.ee_quat_target);
  out.enable_mask = box.enable_mask;
  if (script.active) {
    out.ee_pos_target[2] = scripted_ee_z_target_m(script, obs, phase_step);
    out.enable_mask |= 1 << kArmGroupBit;
  }
  return out;
}

bool HandArmFamily::relabel_action(int from_task, std::span<const float> a, int to_task,
                                   std::span<float> out) const {
  // A scripted arm moves by the phase's clock, not by the policy: only the same script (or none
  // on both sides) commands the same arm for the same output.
  const ArmScript& from = arm_script(from_task);
  const ArmScript& to = arm_script(to_task);
  if (from.active != to.active) return false;
  if (from.active && (from.down_z_m != to.down_z_m || from.up_z_m != to.up_z_m ||
                      from.down_fraction != to.down_fraction)) {
    return false;
  }
  return TaskFamily::relabel_action(from_task, a, to_task, out);
}

}  // namespace mtrf::host
