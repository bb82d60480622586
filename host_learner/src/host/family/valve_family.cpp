// The valve family (valve_family.hpp). Sources of each formula:
//   recenter  released code r3l/r3l_envs/inhand_env/reposition.py + base.py get_reward_dict:
//             -|palm - object| - |object_xy - goal_xy| + span term (fingers toward a grasp pose,
//             -0.03 |q_hand - pose|); success xy < 0.1 m (the released evaluation, docs/design.md §10;
//             reposition.py's own score used 0.15 m).
//   lift      released pickup.py: -|palm - object| - 2|xy error| - 2|z error| + bonuses when the
//             valve is above two heights (20 + 20 [near goal], 50 + 50 [nearer]) - 2 [palm too
//             low] ("table_clear"); success: valve above the lift height (docs/design.md §10). The
//             released thresholds are prong heights; we use the hub height (no prong sites in the
//             observation). The released option `script_motion` (arm down for 20 of 100 steps,
//             then up) is the scripted arm here (valve.yaml tasks.lift.scripted_arm).
//   flip_up   released flipup.py: -5 |wrist error| - 2 |object - goal| + 10 [wrist error < 0.2]
//             + 1 [lifted] + 50 [wrist error < 0.2 and object within 0.075 m] - 5 [dropped];
//             success: lifted and wrist within pi/6 of palm-up (docs/design.md §10). The released code
//             also penalises the arm's yaw error; TaskState has only the wrist roll, so the flip-up
//             box holds the ee rotation about y and z at 0 instead.
//   reorient  released rotate.py (SawyerDhandInHandObjectReorientMidairFixed): -5 |object - goal|
//             - |angle error mod 120 deg| + 10 [xyz < 0.1 and angle < 0.25] + 50 [xyz < 0.075 and
//             angle < 0.1] - 5 [dropped]; success: angle error < 0.2 rad mod 120 deg (docs/design.md
//             §10) while lifted. The valve angle is the object's XYZ Euler z: the direction of
//             prong 0 projected on the table plane, as the released code computes it.
//   perturb   reward 0 here: the trainer adds the RND novelty (docs/design.md §9). Never "succeeds".
// Selection function: the paper's appendix D listing for the in-hand tasks (recentre until the
// object is near the centre, then lift, flip up while the wrist is not palm-up, then reorient);
// the paper does not say when its perturbation task runs: we run it after a successful
// reorientation, so the object leaves the hand and the earlier tasks practise from new states.
#include "mtrf/host/family/valve_family.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mtrf::host {
namespace {

enum ValveTask : int { kRecenter = 0, kLift, kFlipUp, kReorient, kPerturb };

TaskGraph valve_graph() {
  // Declared edges: success moves along the chain; failure repeats or falls back to an earlier
  // task (a drop lands the object on the table: recentre or lift again). Every task reaches
  // recenter, so the graph is strongly connected.
  return TaskGraph({"recenter", "lift", "flip_up", "reorient", "perturb"}, {{kRecenter, kRecenter},
                                                                            {kRecenter, kLift},
                                                                            {kLift, kRecenter},
                                                                            {kLift, kLift},
                                                                            {kLift, kFlipUp},
                                                                            {kFlipUp, kRecenter},
                                                                            {kFlipUp, kLift},
                                                                            {kFlipUp, kFlipUp},
                                                                            {kFlipUp, kReorient},
                                                                            {kReorient, kRecenter},
                                                                            {kReorient, kLift},
                                                                            {kReorient, kFlipUp},
                                                                            {kReorient, kReorient},
                                                                            {kReorient, kPerturb},
                                                                            {kPerturb, kRecenter},
                                                                            {kPerturb, kLift},
                                                                            {kPerturb, kFlipUp},
                                                                            {kPerturb, kReorient}});
}

double norm3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double norm_xy(const std::array<double, 3>& a, double x, double y) {
  return std::hypot(a[0] - x, a[1] - y);
}

std::array<double, 3> arr3(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

class ValveFamily final : public HandArmFamily {
 public:
  explicit ValveFamily(FamilyConfig& config) : HandArmFamily("valve", valve_graph(), config) {
    lifted_z_m_ = config.number("lifted_z_m", 0.0, 1.0);

    const std::string rc = "tasks.recenter.";
    const std::vector<double> goal_xy = config.numbers(rc + "goal_xy_m", 2, -1.0, 1.0);
    recenter_goal_xy_ = {goal_xy[0], goal_xy[1]};
    recenter_radius_m_ = config.number(rc + "success_radius_m", 0.0, 1.0);
    recenter_w_reach_ = config.number(rc + "reach_weight", 0.0, 100.0);
    recenter_w_xy_ = config.number(rc + "xy_weight", 0.0, 100.0);
    recenter_w_span_ = config.number(rc + "span_weight", 0.0, 100.0);
    span_pose_rad_ = config.numbers(rc + "span_pose_rad", kHandJoints, -4.0, 4.0);

    const std::string li = "tasks.lift.";
    lift_goal_m_ = arr3(config.numbers(li + "goal_m", 3, -1.0, 1.0));
    lift_w_reach_ = config.number(li + "reach_weight", 0.0, 100.0);
    lift_w_xy_ = config.number(li + "xy_weight", 0.0, 100.0);
    lift_w_z_ = config.number(li + "z_weight", 0.0, 100.0);
    lift_small_z_m_ = config.number(li + "small_bonus_z_m", 0.0, 1.0);
    lift_small_bonus_ = config.number(li + "small_bonus", 0.0, 1000.0);
    lift_small_near_m_ = config.number(li + "small_bonus_near_m", 0.0, 1.0);
    lift_small_near_bonus_ = config.number(li + "small_bonus_near", 0.0, 1000.0);
    lift_big_bonus_ = config.number(li + "big_bonus", 0.0, 1000.0);
    lift_big_near_m_ = config.number(li + "big_bonus_near_m", 0.0, 1.0);
    lift_big_near_bonus_ = config.number(li + "big_bonus_near", 0.0, 1000.0);
    lift_table_clear_z_m_ = config.number(li + "table_clear_z_m", -1.0, 1.0);
    lift_table_clear_penalty_ = config.number(li + "table_clear_penalty", 0.0, 1000.0);

    const std::string fl = "tasks.flip_up.";
    flip_goal_m_ = arr3(config.numbers(fl + "goal_m", 3, -1.0, 1.0));
    flip_upright_rad_ = config.number(fl + "wrist_upright_rad", -4.0, 4.0);
    flip_success_tol_rad_ = config.number(fl + "success_tolerance_rad", 0.0, 4.0);
    flip_w_wrist_ = config.number(fl + "wrist_weight", 0.0, 100.0);
    flip_w_xyz_ = config.number(fl + "xyz_weight", 0.0, 100.0);
    flip_bonus_tol_rad_ = config.number(fl + "bonus_tolerance_rad", 0.0, 4.0);
    flip_small_bonus_ = config.number(fl + "small_bonus", 0.0, 1000.0);
    flip_lifted_bonus_ = config.number(fl + "lifted_bonus", 0.0, 1000.0);
    flip_big_near_m_ = config.number(fl + "big_bonus_near_m", 0.0, 1.0);
    flip_big_bonus_ = config.number(fl + "big_bonus", 0.0, 1000.0);
    flip_drop_penalty_ = config.number(fl + "drop_penalty", 0.0, 1000.0);

    const std::string re = "tasks.reorient.";
    reorient_goal_m_ = arr3(config.numbers(re + "goal_m", 3, -1.0, 1.0));
    reorient_goal_angle_rad_ = config.number(re + "goal_angle_rad", -4.0, 4.0);
    reorient_symmetry_rad_ = config.number(re + "symmetry_rad", 0.01, 7.0);
    reorient_success_rad_ = config.number(re + "success_angle_rad", 0.0, 4.0);
    reorient_w_xyz_ = config.number(re + "xyz_weight", 0.0, 100.0);
    reorient_w_angle_ = config.number(re + "angle_weight", 0.0, 100.0);
    reorient_small_xyz_m_ = config.number(re + "small_bonus_xyz_m", 0.0, 1.0);
    reorient_small_angle_rad_ = config.number(re + "small_bonus_angle_rad", 0.0, 4.0);
    reorient_small_bonus_ = config.number(re + "small_bonus", 0.0, 1000.0);
    reorient_big_xyz_m_ = config.number(re + "big_bonus_xyz_m", 0.0, 1.0);
    reorient_big_angle_rad_ = config.number(re + "big_bonus_angle_rad", 0.0, 4.0);
    reorient_big_bonus_ = config.number(re + "big_bonus", 0.0, 1000.0);
    reorient_drop_penalty_ = config.number(re + "drop_penalty", 0.0, 1000.0);

    for (const std::string& task : graph().tasks()) {
      if (!config.has("tasks." + task)) {
        config.fail("tasks." + task, "<missing>", "every task of the family needs a section");
      }
    }
    config.check_keys("tasks", graph().tasks());
    config.finish();
    set_constants_json(config.constants_json());
  }

  int forward_task() const override { return kReorient; }
  bool is_perturbation(int task) const override { return task == kPerturb; }

  double reward(int task, const TaskState& s) const override {
    const auto& o = s.obj_pos_m;
    const auto& h = s.hand_pos_m;
    switch (task) {
      case kRecenter: {
        double span = 0;
        for (std::size_t j = 0; j < span_pose_rad_.size() && j < s.hand_q_rad.size(); ++j) {
          span += (s.hand_q_rad[j] - span_pose_rad_[j]) * (s.hand_q_rad[j] - span_pose_rad_[j]);
        }
        return -recenter_w_reach_ * norm3(h, o) -
               recenter_w_xy_ * norm_xy(o, recenter_goal_xy_[0], recenter_goal_xy_[1]) -
               recenter_w_span_ * std::sqrt(span);
      }
      case kLift: {
        const double to_goal = norm3(o, lift_goal_m_);
        double r = -lift_w_reach_ * norm3(h, o) -
                   lift_w_xy_ * norm_xy(o, lift_goal_m_[0], lift_goal_m_[1]) -
                   lift_w_z_ * std::abs(o[2] - lift_goal_m_[2]);
        if (o[2] > lift_small_z_m_) {
          r += lift_small_bonus_ + (to_goal < lift_small_near_m_ ? lift_small_near_bonus_ : 0.0);
        }
        if (o[2] > lifted_z_m_) {
          r += lift_big_bonus_ + (to_goal < lift_big_near_m_ ? lift_big_near_bonus_ : 0.0);
        }
        if (h[2] < lift_table_clear_z_m_) r -= lift_table_clear_penalty_;
        return r;
      }
      case kFlipUp: {
        const double wrist_err = std::abs(wrap_angle(s.wrist_rot_x_rad - flip_upright_rad_));
        const double to_goal = norm3(o, flip_goal_m_);
        const bool lifted = o[2] > lifted_z_m_;
        double r = -flip_w_wrist_ * wrist_err - flip_w_xyz_ * to_goal;
        if (wrist_err < flip_bonus_tol_rad_) r += flip_small_bonus_;
        if (lifted) r += flip_lifted_bonus_;
        if (wrist_err < flip_bonus_tol_rad_ && to_goal < flip_big_near_m_) r += flip_big_bonus_;
        if (!lifted) r -= flip_drop_penalty_;
        return r;
      }
      case kReorient: {
        const double to_goal = norm3(o, reorient_goal_m_);
        const double angle = angle_error(s);
        double r = -reorient_w_xyz_ * to_goal - reorient_w_angle_ * angle;
        if (to_goal < reorient_small_xyz_m_ && angle < reorient_small_angle_rad_) {
          r += reorient_small_bonus_;
        }
        if (to_goal < reorient_big_xyz_m_ && angle < reorient_big_angle_rad_) {
          r += reorient_big_bonus_;
        }
        if (o[2] <= lifted_z_m_) r -= reorient_drop_penalty_;
        return r;
      }
      case kPerturb: return 0.0;
      default: break;
    }
    throw FamilyError("family 'valve': no task " + std::to_string(task));
  }

  bool success(int task, const TaskState& s) const override {
    if (!s.object_valid) return false;
    const auto& o = s.obj_pos_m;
    switch (task) {
      case kRecenter:
        return norm_xy(o, recenter_goal_xy_[0], recenter_goal_xy_[1]) < recenter_radius_m_;
      case kLift: return o[2] > lifted_z_m_;
      case kFlipUp: return o[2] > lifted_z_m_ && wrist_upright(s);
      case kReorient: return o[2] > lifted_z_m_ && angle_error(s) < reorient_success_rad_;
      case kPerturb: return false;
      default: break;
    }
    throw FamilyError("family 'valve': no task " + std::to_string(task));
  }

  int select(const TaskState& s) const override {
    const int prev = s.prev_task.empty() ? -1 : task_index(s.prev_task);
    // A successful reorientation hands over to the perturbation task.
    if (prev == kReorient && success(kReorient, s)) return kPerturb;
    int wanted = kRecenter;
    if (!s.object_valid) {
      wanted = kRecenter;  // no pose to judge from: the task every task may hand over to
    } else if (s.obj_pos_m[2] <= lifted_z_m_) {
      wanted = success(kRecenter, s) ? kLift : kRecenter;
    } else {
      wanted = wrist_upright(s) ? kReorient : kFlipUp;
    }
    if (prev < 0 || graph().has_edge(prev, wanted)) return wanted;
    // Not a declared successor (e.g. the object ended up in the hand during recenter): the
    // nearest earlier task of the chain that is one. recenter always is.
    for (int t = wanted - 1; t > kRecenter; --t) {
      if (graph().has_edge(prev, t)) return t;
    }
    return kRecenter;
  }

 private:
  double angle_error(const TaskState& s) const {
    return circle_distance_mod(s.obj_rot_rad[2], reorient_goal_angle_rad_, reorient_symmetry_rad_);
  }
  bool wrist_upright(const TaskState& s) const {
    return std::abs(wrap_angle(s.wrist_rot_x_rad - flip_upright_rad_)) < flip_success_tol_rad_;
  }

  double lifted_z_m_ = 0;
  std::array<double, 2> recenter_goal_xy_{};
  double recenter_radius_m_ = 0, recenter_w_reach_ = 0, recenter_w_xy_ = 0, recenter_w_span_ = 0;
  std::vector<double> span_pose_rad_;
  std::array<double, 3> lift_goal_m_{};
  double lift_w_reach_ = 0, lift_w_xy_ = 0, lift_w_z_ = 0, lift_small_z_m_ = 0;
  double lift_small_bonus_ = 0, lift_small_near_m_ = 0, lift_small_near_bonus_ = 0;
  double lift_big_bonus_ = 0, lift_big_near_m_ = 0, lift_big_near_bonus_ = 0;
  double lift_table_clear_z_m_ = 0, lift_table_clear_penalty_ = 0;
  std::array<double, 3> flip_goal_m_{};
  double flip_upright_rad_ = 0, flip_success_tol_rad_ = 0, flip_w_wrist_ = 0, flip_w_xyz_ = 0;
  double flip_bonus_tol_rad_ = 0, flip_small_bonus_ = 0, flip_lifted_bonus_ = 0;
  double flip_big_near_m_ = 0, flip_big_bonus_ = 0, flip_drop_penalty_ = 0;
  std::array<double, 3> reorient_goal_m_{};
  double reorient_goal_angle_rad_ = 0, reorient_symmetry_rad_ = 0, reorient_success_rad_ = 0;
  double reorient_w_xyz_ = 0, reorient_w_angle_ = 0;
  double reorient_small_xyz_m_ = 0, reorient_small_angle_rad_ = 0, reorient_small_bonus_ = 0;
  double reorient_big_xyz_m_ = 0, reorient_big_angle_rad_ = 0, reorient_big_bonus_ = 0;
  double reorient_drop_penalty_ = 0;
};

}  // namespace

double circle_distance_mod(double a, double b, double period) {
  double r = std::fmod(std::abs(a - b), period);
  return std::min(r, period - r);
}

std::unique_ptr<TaskFamily> make_valve_family(const std::string& yaml_path) {
  FamilyConfig config(yaml_path);
  return std::make_unique<ValveFamily>(config);
}

}  // namespace mtrf::host
