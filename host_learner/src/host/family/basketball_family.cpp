// Basketball family (basketball_family.hpp).
//
// Sources: the released MTRF code (facebookresearch/MTRF, MTRF/r3l/r3l/r3l_envs/inhand_env/),
// SawyerDhandInHandDodecahedronBasketPhased in basket.py (phases reposition, pickup, perturb,
// reposition-midair = our dunk) and the phase environments it builds:
//   recenter  reposition.py: -|palm - ball| - |ball_xy - goal_xy|; success xy < 0.1 m
//             (docs/design.md §10).
//   lift      pickup.py: -|palm - ball| - 2|xy - goal_xy| - 2|z - goal_z|, bonus 20 (+20 within
//             0.2 m of the goal) above a first height, 50 (+50 within 0.1 m) above a second, -2
//             while the palm is below the table-clearance height. Success: the ball carried
//             above the graph's carry height (the graph then moves on to the dunk).
//   dunk      basket.py BasketFixed: -2|xy - target_xy| - 2|z - target_z|, +10 within 0.1 m of
//             the target, +50 within 0.05 m, -1 when dropped; the target is a point above the
//             rim centre (released: 0.175 m above its hoop site). Success (ours; the released
//             pickup's solved test used 0.1 m): within success_distance_m of the target, i.e.
//             over the rim's opening, ready to drop through.
//   graph     basket.py BasketPhased.task_graph: below the carry height and far from the goal ->
//             recenter (a failed recenter -> perturb), below it and centred -> lift, above it ->
//             dunk. The released environment let go of the ball after each dunk phase; here the
//             policy does (a ball let go over the rim lands under the hoop -> recenter).
#include "mtrf/host/family/basketball_family.hpp"

#include <cmath>
#include <utility>

namespace mtrf::host {
namespace {

constexpr const char* kFamily = "basketball";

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
  std::vector<std::string> tasks = {"recenter", "lift", "dunk", "perturb"};
  using T = BasketballFamily::Task;
  const std::vector<int> state_tasks = {T::kRecenter, T::kLift, T::kDunk};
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

struct BasketballFamily::Constants {
  double drop_z_m = 0;   // ball centre below: dropped (dunk penalty)
  double carry_z_m = 0;  // ball centre above: carried high (graph: -> dunk)
  std::array<double, 3> rim_center_m{};
  struct {
    std::array<double, 2> goal_xy_m{};
    double success_radius_m = 0, reach_weight = 0;
  } recenter;
  struct {
    double goal_z_m = 0, reach_weight = 0, xy_weight = 0, z_weight = 0;
    double small_bonus_z_m = 0, small_bonus = 0, small_bonus_near_m = 0;
    double big_bonus_z_m = 0, big_bonus = 0, big_bonus_near_m = 0;
    double table_clear_z_m = 0, table_clear_weight = 0;
  } lift;
  struct {
    double above_rim_m = 0, xy_weight = 0, z_weight = 0;
    double small_bonus_m = 0, small_bonus = 0, big_bonus_m = 0, big_bonus = 0;
    double drop_penalty = 0, success_distance_m = 0;
  } dunk;
};

BasketballFamily::BasketballFamily(FamilyConfig& config)
    : HandArmFamily(kFamily, make_graph(), config) {
  auto c = std::make_shared<Constants>();
  config.check_keys("", {"robot_file", "scene_file", "phase_steps", "arena", "action", "drop_z_m",
                         "carry_z_m", "hoop", "tasks"});
  config.check_keys("tasks", graph().tasks());
  const std::vector<std::string> common = {"enable", "box_lo", "box_hi", "scripted_arm"};
  auto known = [&](std::vector<std::string> own) {
    own.insert(own.end(), common.begin(), common.end());
    return own;
  };

  c->drop_z_m = config.number("drop_z_m", 0.0, 1.0);
  c->carry_z_m = config.number("carry_z_m", 0.0, 1.0);
  if (c->carry_z_m < c->drop_z_m) {
    config.fail("carry_z_m", json_number(c->carry_z_m),
                "must be >= drop_z_m = " + json_number(c->drop_z_m));
  }
  config.check_keys("hoop", {"rim_center_m"});
  const std::vector<double> rim = config.numbers("hoop.rim_center_m", 3, -2.0, 2.0);
  c->rim_center_m = {rim[0], rim[1], rim[2]};

  const std::string rc = "tasks.recenter.";
  config.check_keys("tasks.recenter", known({"goal_xy_m", "success_radius_m", "reach_weight"}));
  const std::vector<double> goal = config.numbers(rc + "goal_xy_m", 2, -2.0, 2.0);
  c->recenter.goal_xy_m = {goal[0], goal[1]};
  c->recenter.success_radius_m = config.number(rc + "success_radius_m", 0.001, 1.0);
  c->recenter.reach_weight = config.number(rc + "reach_weight", 0.0, 100.0);

  const std::string li = "tasks.lift.";
  config.check_keys("tasks.lift",
                    known({"goal_z_m", "reach_weight", "xy_weight", "z_weight", "small_bonus_z_m",
                           "small_bonus", "small_bonus_near_m", "big_bonus_z_m", "big_bonus",
                           "big_bonus_near_m", "table_clear_z_m", "table_clear_weight"}));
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
  if (c->lift.big_bonus_z_m < c->lift.small_bonus_z_m) {
    config.fail(li + "big_bonus_z_m", json_number(c->lift.big_bonus_z_m),
                "must be >= tasks.lift.small_bonus_z_m = " + json_number(c->lift.small_bonus_z_m));
  }
  if (c->lift.goal_z_m <= c->carry_z_m) {
    config.fail(li + "goal_z_m", json_number(c->lift.goal_z_m),
                "must be > carry_z_m = " + json_number(c->carry_z_m) +
                    " (a lift that reaches its goal hands over to the dunk)");
  }

  const std::string du = "tasks.dunk.";
  config.check_keys("tasks.dunk",
                    known({"above_rim_m", "xy_weight", "z_weight", "small_bonus_m", "small_bonus",
                           "big_bonus_m", "big_bonus", "drop_penalty", "success_distance_m"}));
  c->dunk.above_rim_m = config.number(du + "above_rim_m", 0.0, 0.5);
  c->dunk.xy_weight = config.number(du + "xy_weight", 0.0, 100.0);
  c->dunk.z_weight = config.number(du + "z_weight", 0.0, 100.0);
  c->dunk.small_bonus_m = config.number(du + "small_bonus_m", 0.0, 2.0);
  c->dunk.small_bonus = config.number(du + "small_bonus", 0.0, 1000.0);
  c->dunk.big_bonus_m = config.number(du + "big_bonus_m", 0.0, 2.0);
  c->dunk.big_bonus = config.number(du + "big_bonus", 0.0, 1000.0);
  c->dunk.drop_penalty = config.number(du + "drop_penalty", 0.0, 1000.0);
  c->dunk.success_distance_m = config.number(du + "success_distance_m", 0.001, 0.5);

  config.check_keys("tasks.perturb", common);

  config.finish();
  set_constants_json(config.constants_json());
  c_ = std::move(c);
}

std::vector<std::string> BasketballFamily::columns() const {
  return {"obj_x", "obj_y", "obj_z", "hand_x", "hand_y", "hand_z", "prev_task"};
}

std::array<double, 3> BasketballFamily::dunk_target_m() const {
  return {c_->rim_center_m[0], c_->rim_center_m[1], c_->rim_center_m[2] + c_->dunk.above_rim_m};
}

double BasketballFamily::reward(int task, const TaskState& s) const {
  task_name(task);  // throws for a task outside the family
  const Constants& c = *c_;
  const std::array<double, 3>& p = s.obj_pos_m;
  const double reach = norm3(s.hand_pos_m, p);
  const double xy_to_goal = norm2(p[0] - c.recenter.goal_xy_m[0], p[1] - c.recenter.goal_xy_m[1]);
  switch (static_cast<Task>(task)) {
    case kRecenter: return -c.recenter.reach_weight * reach - xy_to_goal;
    case kLift: {
      const std::array<double, 3> goal = {c.recenter.goal_xy_m[0], c.recenter.goal_xy_m[1],
                                          c.lift.goal_z_m};
      const double d = norm3(p, goal);
      double r = -c.lift.reach_weight * reach - c.lift.xy_weight * xy_to_goal -
                 c.lift.z_weight * std::abs(p[2] - c.lift.goal_z_m);
      if (p[2] > c.lift.small_bonus_z_m) {
        r += c.lift.small_bonus * (1 + indicator(d < c.lift.small_bonus_near_m));
      }
      if (p[2] > c.lift.big_bonus_z_m) {
        r += c.lift.big_bonus * (1 + indicator(d < c.lift.big_bonus_near_m));
      }
      r -= c.lift.table_clear_weight * indicator(s.hand_pos_m[2] < c.lift.table_clear_z_m);
      return r;
    }
    case kDunk: {
      const std::array<double, 3> target = dunk_target_m();
      const double d = norm3(p, target);
      return -c.dunk.xy_weight * norm2(p[0] - target[0], p[1] - target[1]) -
             c.dunk.z_weight * std::abs(p[2] - target[2]) +
             c.dunk.small_bonus * indicator(d < c.dunk.small_bonus_m) +
             c.dunk.big_bonus * indicator(d < c.dunk.big_bonus_m) -
             c.dunk.drop_penalty * indicator(p[2] < c.drop_z_m);
    }
    case kPerturb: return 0.0;  // novelty (RND) is the trainer's
  }
  return 0.0;
}

bool BasketballFamily::success(int task, const TaskState& s) const {
  task_name(task);  // throws for a task outside the family
  if (!s.object_valid) return false;
  const Constants& c = *c_;
  const std::array<double, 3>& p = s.obj_pos_m;
  switch (static_cast<Task>(task)) {
    case kRecenter:
      return norm2(p[0] - c.recenter.goal_xy_m[0], p[1] - c.recenter.goal_xy_m[1]) <
             c.recenter.success_radius_m;
    case kLift: return p[2] > c.carry_z_m;
    case kDunk: return norm3(p, dunk_target_m()) < c.dunk.success_distance_m;
    case kPerturb: return false;
  }
  return false;
}

int BasketballFamily::select(const TaskState& s) const {
  const Constants& c = *c_;
  const int prev = s.prev_task.empty() ? -1 : task_index(s.prev_task);
  // A lost object (stale pose) is treated as one far from the goal on the table.
  if (s.object_valid && s.obj_pos_m[2] > c.carry_z_m) return kDunk;
  if (s.object_valid && success(kRecenter, s)) return kLift;
  return prev == kRecenter ? kPerturb : kRecenter;
}

std::unique_ptr<TaskFamily> make_basketball_family(const std::string& yaml_path) {
  FamilyConfig config(yaml_path);
  return std::make_unique<BasketballFamily>(config);
}

}  // namespace mtrf::host
