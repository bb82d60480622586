// Pipe insertion family (pipe_family.hpp).
//
// Sources. The released MTRF code (facebookresearch/MTRF, MTRF/r3l/r3l/r3l_envs/inhand_env/)
// ships the pipe object and its pickup reward (pickup.py, ObjectType.Pipe) but no insertion,
// removal or pipe task graph; the paper's appendix A/D text was not available to us. So:
//   recenter  reposition.py: -|palm - object| - |object_xy - goal_xy|; success xy < 0.1 m
//             (docs/design.md §10, the released evaluation threshold).
//   lift      pickup.py (pipe variant): -|palm - object| - 2|xy - goal_xy| - 2|z - goal_z|,
//             bonuses 20 (+20 within 0.2 m of the goal) once both pipe ends clear a first height
//             and 50 (+50 within 0.1 m) once both clear a second height, -2 while the palm is
//             below the table-clearance height. The released heights are world z of its own table
//             (0.77 / 0.85 m); ours are plausible heights above our table.
//   insert_approach, insert, remove: our choice, in the released code's style (negative
//             distances, fixed bonuses, the -5 drop penalty of flipup.py/bulb.py) and with the
//             released pipe observation's idea of an axis-alignment error
//             (object_parallel_to_target_parallel_err, base.py).
//   graph     the released task graphs' pattern (bulb.py / basket.py *Phased.task_graph): the
//             state picks the task; a failed recenter is followed by the perturbation task.
#include "mtrf/host/family/pipe_family.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mtrf::host {
namespace {

constexpr const char* kFamily = "pipe";

double norm2(double x, double y) {
  return std::sqrt(x * x + y * y);
}
double norm3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
double indicator(bool b) {
  return b ? 1.0 : 0.0;
}

TaskGraph make_graph() {
  std::vector<std::string> tasks = {"recenter", "lift",   "insert_approach",
                                    "insert",   "remove", "perturb"};
  using T = PipeFamily::Task;
  // Every task may lead to the task of any state region (the object can fall at any time);
  // the perturbation task follows a recenter that did not succeed (released task graphs).
  const std::vector<int> state_tasks = {T::kRecenter, T::kLift, T::kInsertApproach, T::kInsert,
                                        T::kRemove};
  std::vector<std::pair<int, int>> edges;
  for (int from = 0; from < static_cast<int>(tasks.size()); ++from) {
    for (int to : state_tasks) {
      if (from == T::kRecenter && to == T::kRecenter) continue;  // perturb instead
      edges.emplace_back(from, to);
    }
  }
  edges.emplace_back(T::kRecenter, T::kPerturb);
  return TaskGraph(std::move(tasks), std::move(edges));
}

}  // namespace

struct PipeFamily::Constants {
  double lifted_z_m = 0;  // object centre above: off the table (graph; drop penalties below it)
  double tip_offset_m = 0, half_length_m = 0;
  std::array<double, 3> mouth_m{};
  double inner_half_width_m = 0;
  struct {
    std::array<double, 2> goal_xy_m{};
    double success_radius_m = 0, reach_weight = 0;
  } recenter;
  struct {
    double goal_z_m = 0, reach_weight = 0, xy_weight = 0, z_weight = 0;
    double small_bonus_z_m = 0, small_bonus = 0, small_bonus_near_m = 0;
    double big_bonus_z_m = 0, big_bonus = 0, big_bonus_near_m = 0;
    double table_clear_z_m = 0, table_clear_weight = 0, success_z_m = 0;
  } lift;
  struct {
    double standoff_m = 0, position_weight = 0, axis_weight = 0;
    double success_distance_m = 0, success_axis_rad = 0, success_bonus = 0, drop_penalty = 0;
  } approach;
  struct {
    double depth_m = 0, position_weight = 0, axis_weight = 0, mouth_bonus = 0;
    double success_depth_m = 0, success_lateral_m = 0, success_bonus = 0, drop_penalty = 0;
  } insert;
  struct {
    double standoff_m = 0, position_weight = 0, success_clear_m = 0, success_bonus = 0;
    double drop_penalty = 0;
  } remove;
};

PipeFamily::PipeFamily(FamilyConfig& config) : HandArmFamily(kFamily, make_graph(), config) {
  auto c = std::make_shared<Constants>();
  config.check_keys("", {"robot_file", "scene_file", "phase_steps", "arena", "action", "lifted_z_m",
                         "pipe", "fitting", "tasks"});
  config.check_keys("tasks", graph().tasks());
  const std::vector<std::string> common = {"enable", "box_lo", "box_hi", "scripted_arm"};
  auto known = [&](std::vector<std::string> own) {
    own.insert(own.end(), common.begin(), common.end());
    return own;
  };

  c->lifted_z_m = config.number("lifted_z_m", 0.0, 1.0);
  config.check_keys("pipe", {"tip_offset_m", "half_length_m"});
  c->tip_offset_m = config.number("pipe.tip_offset_m", 0.01, 1.0);
  c->half_length_m = config.number("pipe.half_length_m", 0.01, 1.0);
  config.check_keys("fitting", {"mouth_m", "inner_half_width_m"});
  const std::vector<double> mouth = config.numbers("fitting.mouth_m", 3, -2.0, 2.0);
  c->mouth_m = {mouth[0], mouth[1], mouth[2]};
  c->inner_half_width_m = config.number("fitting.inner_half_width_m", 0.001, 0.5);

  const std::string rc = "tasks.recenter.";
  config.check_keys("tasks.recenter", known({"goal_xy_m", "success_radius_m", "reach_weight"}));
  const std::vector<double> goal = config.numbers(rc + "goal_xy_m", 2, -2.0, 2.0);
  c->recenter.goal_xy_m = {goal[0], goal[1]};
  c->recenter.success_radius_m = config.number(rc + "success_radius_m", 0.001, 1.0);
  c->recenter.reach_weight = config.number(rc + "reach_weight", 0.0, 100.0);

  const std::string li = "tasks.lift.";
  config.check_keys("tasks.lift", known({"goal_z_m", "reach_weight", "xy_weight", "z_weight",
                                         "small_bonus_z_m", "small_bonus", "small_bonus_near_m",
                                         "big_bonus_z_m", "big_bonus", "big_bonus_near_m",
                                         "table_clear_z_m", "table_clear_weight", "success_z_m"}));
  c->lift.goal_z_m = config.number(li + "goal_z_m", 0.0, 1.0);
  c->lift.reach_weight = config.number(li + "reach_weight", 0.0, 100.0);
  c->lift.xy_weight = config.number(li + "xy_weight", 0.0, 100.0);
  c->lift.z_weight = config.number(li + "z_weight", 0.0, 100.0);
  c->lift.small_bonus_z_m = config.number(li + "small_bonus_z_m", 0.0, 1.0);
  c->lift.small_bonus = config.number(li + "small_bonus", 0.0, 1000.0);
  c->lift.small_bonus_near_m = config.number(li + "small_bonus_near_m", 0.0, 2.0);
  c->lift.big_bonus_z_m = config.number(li + "big_bonus_z_m", 0.0, 1.0);
  c->lift.big_bonus = config.number(li + "big_bonus", 0.0, 1000.0);
  c->lift.big_bonus_near_m = config.number(li + "big_bonus_near_m", 0.0, 2.0);
  c->lift.table_clear_z_m = config.number(li + "table_clear_z_m", 0.0, 1.0);
  c->lift.table_clear_weight = config.number(li + "table_clear_weight", 0.0, 100.0);
  c->lift.success_z_m = config.number(li + "success_z_m", 0.0, 1.0);
  if (c->lift.big_bonus_z_m < c->lift.small_bonus_z_m) {
    config.fail(li + "big_bonus_z_m", json_number(c->lift.big_bonus_z_m),
                "must be >= tasks.lift.small_bonus_z_m = " + json_number(c->lift.small_bonus_z_m));
  }

  const std::string ap = "tasks.insert_approach.";
  config.check_keys("tasks.insert_approach",
                    known({"standoff_m", "position_weight", "axis_weight", "success_distance_m",
                           "success_axis_rad", "success_bonus", "drop_penalty"}));
  c->approach.standoff_m = config.number(ap + "standoff_m", 0.0, 0.5);
  c->approach.position_weight = config.number(ap + "position_weight", 0.0, 100.0);
  c->approach.axis_weight = config.number(ap + "axis_weight", 0.0, 100.0);
  c->approach.success_distance_m = config.number(ap + "success_distance_m", 0.001, 0.5);
  c->approach.success_axis_rad = config.number(ap + "success_axis_rad", 0.001, 1.6);
  c->approach.success_bonus = config.number(ap + "success_bonus", 0.0, 1000.0);
  c->approach.drop_penalty = config.number(ap + "drop_penalty", 0.0, 1000.0);

  const std::string in = "tasks.insert.";
  config.check_keys("tasks.insert", known({"depth_m", "position_weight", "axis_weight",
                                           "mouth_bonus", "success_depth_m", "success_lateral_m",
                                           "success_bonus", "drop_penalty"}));
  c->insert.depth_m = config.number(in + "depth_m", 0.0, 0.5);
  c->insert.position_weight = config.number(in + "position_weight", 0.0, 100.0);
  c->insert.axis_weight = config.number(in + "axis_weight", 0.0, 100.0);
  c->insert.mouth_bonus = config.number(in + "mouth_bonus", 0.0, 1000.0);
  c->insert.success_depth_m = config.number(in + "success_depth_m", 0.001, 0.5);
  c->insert.success_lateral_m = config.number(in + "success_lateral_m", 0.0001, 0.5);
  c->insert.success_bonus = config.number(in + "success_bonus", 0.0, 1000.0);
  c->insert.drop_penalty = config.number(in + "drop_penalty", 0.0, 1000.0);
  if (c->insert.success_lateral_m > c->inner_half_width_m) {
    config.fail(in + "success_lateral_m", json_number(c->insert.success_lateral_m),
                "must be <= fitting.inner_half_width_m = " + json_number(c->inner_half_width_m) +
                    " (an inserted tip is inside the fitting)");
  }

  const std::string re = "tasks.remove.";
  config.check_keys("tasks.remove", known({"standoff_m", "position_weight", "success_clear_m",
                                           "success_bonus", "drop_penalty"}));
  c->remove.standoff_m = config.number(re + "standoff_m", 0.0, 0.5);
  c->remove.position_weight = config.number(re + "position_weight", 0.0, 100.0);
  c->remove.success_clear_m = config.number(re + "success_clear_m", 0.001, 0.5);
  c->remove.success_bonus = config.number(re + "success_bonus", 0.0, 1000.0);
  c->remove.drop_penalty = config.number(re + "drop_penalty", 0.0, 1000.0);

  config.check_keys("tasks.perturb", common);

  // Fingers frozen while inserting (the insert task's box enables no finger group).
  if ((action_box(kInsert).enable_mask & ~(1 << kArmGroupBit)) != 0) {
    config.fail("tasks.insert.enable", "[... finger ...]",
                "the fingers hold the pipe during insertion: enable only [arm]");
  }

  config.finish();
  set_constants_json(config.constants_json());
  c_ = std::move(c);
}

std::vector<std::string> PipeFamily::columns() const {
  return {"obj_x",     "obj_y",  "obj_z",  "obj_rot_x", "obj_rot_y",
          "obj_rot_z", "hand_x", "hand_y", "hand_z",    "prev_task"};
}

std::array<double, 3> PipeFamily::tip_m(const TaskState& s) const {
  // Pipe x axis in the arena frame: first column of R = Rz(c) Ry(b) Rx(a) (XYZ Euler).
  const double b = s.obj_rot_rad[1], cz = s.obj_rot_rad[2];
  const std::array<double, 3> axis = {std::cos(b) * std::cos(cz), std::cos(b) * std::sin(cz),
                                      -std::sin(b)};
  return {s.obj_pos_m[0] + c_->tip_offset_m * axis[0], s.obj_pos_m[1] + c_->tip_offset_m * axis[1],
          s.obj_pos_m[2] + c_->tip_offset_m * axis[2]};
}

double PipeFamily::axis_error_rad(const TaskState& s) {
  // Angle between the pipe's x axis (see tip_m) and +x: cos = R00 = cos(b) cos(c).
  const double cos_angle = std::cos(s.obj_rot_rad[1]) * std::cos(s.obj_rot_rad[2]);
  return std::acos(std::clamp(cos_angle, -1.0, 1.0));
}

double PipeFamily::tip_depth_m(const TaskState& s) const {
  return tip_m(s)[0] - c_->mouth_m[0];
}

double PipeFamily::tip_lateral_m(const TaskState& s) const {
  const std::array<double, 3> tip = tip_m(s);
  return norm2(tip[1] - c_->mouth_m[1], tip[2] - c_->mouth_m[2]);
}

bool PipeFamily::tip_in_fitting(const TaskState& s) const {
  const std::array<double, 3> tip = tip_m(s);
  return tip_depth_m(s) > 0 && std::abs(tip[1] - c_->mouth_m[1]) < c_->inner_half_width_m &&
         std::abs(tip[2] - c_->mouth_m[2]) < c_->inner_half_width_m;
}

double PipeFamily::reward(int task, const TaskState& s) const {
  const Constants& c = *c_;
  const std::array<double, 3>& p = s.obj_pos_m;
  const double reach = norm3(s.hand_pos_m, p);
  const double xy_to_goal = norm2(p[0] - c.recenter.goal_xy_m[0], p[1] - c.recenter.goal_xy_m[1]);
  const bool dropped = p[2] < c.lifted_z_m;
  task_name(task);  // throws for a task outside the family
  switch (static_cast<Task>(task)) {
    case kRecenter: return -c.recenter.reach_weight * reach - xy_to_goal;
    case kLift: {
      const std::array<double, 3> goal = {c.recenter.goal_xy_m[0], c.recenter.goal_xy_m[1],
                                          c.lift.goal_z_m};
      const double d = norm3(p, goal);
      // Lowest pipe end: the centre minus half the pipe's vertical extent.
      const double low_end_z = p[2] - c.half_length_m * std::abs(std::sin(s.obj_rot_rad[1]));
      double r = -c.lift.reach_weight * reach - c.lift.xy_weight * xy_to_goal -
                 c.lift.z_weight * std::abs(p[2] - c.lift.goal_z_m);
      if (low_end_z > c.lift.small_bonus_z_m) {
        r += c.lift.small_bonus * (1 + indicator(d < c.lift.small_bonus_near_m));
      }
      if (low_end_z > c.lift.big_bonus_z_m) {
        r += c.lift.big_bonus * (1 + indicator(d < c.lift.big_bonus_near_m));
      }
      r -= c.lift.table_clear_weight * indicator(s.hand_pos_m[2] < c.lift.table_clear_z_m);
      return r;
    }
    case kInsertApproach: {
      const std::array<double, 3> standoff = {c.mouth_m[0] - c.approach.standoff_m, c.mouth_m[1],
                                              c.mouth_m[2]};
      return -c.approach.position_weight * norm3(tip_m(s), standoff) -
             c.approach.axis_weight * axis_error_rad(s) +
             c.approach.success_bonus * indicator(success(kInsertApproach, s)) -
             c.approach.drop_penalty * indicator(dropped);
    }
    case kInsert: {
      const std::array<double, 3> seated = {c.mouth_m[0] + c.insert.depth_m, c.mouth_m[1],
                                            c.mouth_m[2]};
      return -c.insert.position_weight * norm3(tip_m(s), seated) -
             c.insert.axis_weight * axis_error_rad(s) +
             c.insert.mouth_bonus * indicator(tip_in_fitting(s)) +
             c.insert.success_bonus * indicator(success(kInsert, s)) -
             c.insert.drop_penalty * indicator(dropped);
    }
    case kRemove: {
      const std::array<double, 3> out = {c.mouth_m[0] - c.remove.standoff_m, c.mouth_m[1],
                                         c.mouth_m[2]};
      return -c.remove.position_weight * norm3(tip_m(s), out) +
             c.remove.success_bonus * indicator(success(kRemove, s)) -
             c.remove.drop_penalty * indicator(dropped);
    }
    case kPerturb: return 0.0;  // novelty (RND) is the trainer's
  }
  return 0.0;
}

bool PipeFamily::success(int task, const TaskState& s) const {
  task_name(task);  // throws for a task outside the family
  if (!s.object_valid) return false;
  const Constants& c = *c_;
  const std::array<double, 3>& p = s.obj_pos_m;
  switch (static_cast<Task>(task)) {
    case kRecenter:
      return norm2(p[0] - c.recenter.goal_xy_m[0], p[1] - c.recenter.goal_xy_m[1]) <
             c.recenter.success_radius_m;
    case kLift: return p[2] > c.lift.success_z_m;
    case kInsertApproach: {
      const std::array<double, 3> standoff = {c.mouth_m[0] - c.approach.standoff_m, c.mouth_m[1],
                                              c.mouth_m[2]};
      return norm3(tip_m(s), standoff) < c.approach.success_distance_m &&
             axis_error_rad(s) < c.approach.success_axis_rad;
    }
    case kInsert:
      return tip_depth_m(s) >= c.insert.success_depth_m &&
             tip_lateral_m(s) <= c.insert.success_lateral_m;
    case kRemove:
      // Out of the fitting and still held (not dropped on the table).
      return tip_depth_m(s) <= -c.remove.success_clear_m && p[2] > c.lifted_z_m;
    case kPerturb: return false;
  }
  return false;
}

int PipeFamily::select(const TaskState& s) const {
  const Constants& c = *c_;
  const int prev = s.prev_task.empty() ? -1 : task_index(s.prev_task);
  const std::array<double, 3>& p = s.obj_pos_m;
  // A lost object (stale pose) is treated as one far from the goal on the table.
  const bool on_table = !s.object_valid || p[2] <= c.lifted_z_m;
  if (on_table) {
    if (s.object_valid && success(kRecenter, s)) return kLift;
    return prev == kRecenter ? kPerturb : kRecenter;
  }
  if (tip_in_fitting(s)) {
    // Fully in: practise removal; part-way in: keep inserting, unless removal is under way.
    if (success(kInsert, s) || prev == kRemove) return kRemove;
    return kInsert;
  }
  return success(kInsertApproach, s) ? kInsert : kInsertApproach;
}

std::unique_ptr<TaskFamily> make_pipe_family(const std::string& yaml_path) {
  FamilyConfig config(yaml_path);
  return std::make_unique<PipeFamily>(config);
}

}  // namespace mtrf::host
