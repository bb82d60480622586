// Lightbulb family (lightbulb_family.hpp).
//
// Sources: the released MTRF code (facebookresearch/MTRF, MTRF/r3l/r3l/r3l_envs/inhand_env/),
// SawyerDhandInHandDodecahedronBulbPhased in bulb.py and the phase environments it builds:
//   recenter        reposition.py: -|palm - object| - |object_xy - goal_xy|; success xy < 0.1 m
//                   (docs/design.md §10).
//   pickup          pickup.py: -|palm - object| - 2|xy - goal_xy| - 2|z - goal_z|, bonus 20
//                   (+20 within 0.2 m of the goal) above a first height, 50 (+50 within 0.1 m)
//                   above a second, -2 while the palm is below the table-clearance height.
//   flip_up         flipup.py: -5|wrist roll error| - 2|object - flip target|, bonus 10 when the
//                   wrist error < 0.2 rad, +1 while lifted, 50 when also within 0.075 m of the
//                   target, -5 when dropped. The released reward also weighs the wrist's yaw error
//                   by 5; TaskState carries only the roll, so that term is left out. Success
//                   (docs/design.md §10): lifted and the wrist within pi/6 of palm-up.
//   bulb_insertion  bulb.py BulbFixed: -|xy - socket_xy| - 2|z - seated_z|, +1 within 0.1 m in xy,
//                   +10 when also within a 3-D radius, -5 when dropped; plus our upright term
//                   (-w * tilt): our socket, unlike the released target point, only takes an
//                   upright bulb. Success (ours): base seated (xy, z) and upright.
//   graph           bulb.py BulbPhased.task_graph: on the table and far -> recenter (a failed
//                   recenter -> perturb), on the table and centred -> pickup, lifted with the
//                   wrist off palm-up -> flip_up, lifted and palm-up -> bulb_insertion. Two
//                   changes for our scene: (1) the released insertion test also asks the bulb to
//                   be within 0.2 m (xy) of the flip target; our lamp stands 0.3 m from it, so
//                   that test would send every bulb brought to the socket back to flip_up, and we
//                   drop it; (2) the released code let go of the bulb after each insertion phase
//                   and it fell back into the arena; our socket keeps a seated bulb, so a seated
//                   bulb counts as "not centred": recenter takes it out and back to the centre.
#include "mtrf/host/family/lightbulb_family.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mtrf::host {
namespace {

constexpr const char* kFamily = "lightbulb";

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
  std::vector<std::string> tasks = {"recenter", "pickup", "flip_up", "bulb_insertion", "perturb"};
  using T = LightbulbFamily::Task;
  const std::vector<int> state_tasks = {T::kRecenter, T::kPickup, T::kFlipUp, T::kBulbInsertion};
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

struct LightbulbFamily::Constants {
  double lifted_z_m = 0;  // bulb centre above: off the table (graph; drop penalties below it)
  std::array<double, 3> socket_mouth_m{};
  struct {
    std::array<double, 2> goal_xy_m{};
    double success_radius_m = 0, reach_weight = 0;
  } recenter;
  struct {
    double goal_z_m = 0, reach_weight = 0, xy_weight = 0, z_weight = 0;
    double small_bonus_z_m = 0, small_bonus = 0, small_bonus_near_m = 0;
    double big_bonus_z_m = 0, big_bonus = 0, big_bonus_near_m = 0;
    double table_clear_z_m = 0, table_clear_weight = 0, success_z_m = 0;
  } pickup;
  struct {
    std::array<double, 3> target_m{};
    double palm_up_wrist_x_rad = 0, wrist_weight = 0, position_weight = 0;
    double wrist_bonus_rad = 0, wrist_bonus = 0, lifted_bonus = 0;
    double big_bonus_m = 0, big_bonus = 0, drop_penalty = 0, success_wrist_rad = 0;
  } flip_up;
  struct {
    double seat_offset_m = 0, xy_weight = 0, z_weight = 0, upright_weight = 0;
    double small_bonus_xy_m = 0, small_bonus = 0, big_bonus_m = 0, big_bonus = 0;
    double drop_penalty = 0, success_xy_m = 0, success_z_m = 0, success_tilt_rad = 0;
  } insertion;
};

LightbulbFamily::LightbulbFamily(FamilyConfig& config)
    : HandArmFamily(kFamily, make_graph(), config) {
  auto c = std::make_shared<Constants>();
  config.check_keys("", {"robot_file", "scene_file", "phase_steps", "arena", "action", "lifted_z_m",
                         "lamp", "tasks"});
  config.check_keys("tasks", graph().tasks());
  const std::vector<std::string> common = {"enable", "box_lo", "box_hi", "scripted_arm"};
  auto known = [&](std::vector<std::string> own) {
    own.insert(own.end(), common.begin(), common.end());
    return own;
  };

  c->lifted_z_m = config.number("lifted_z_m", 0.0, 1.0);
  config.check_keys("lamp", {"socket_mouth_m"});
  const std::vector<double> mouth = config.numbers("lamp.socket_mouth_m", 3, -2.0, 2.0);
  c->socket_mouth_m = {mouth[0], mouth[1], mouth[2]};

  const std::string rc = "tasks.recenter.";
  config.check_keys("tasks.recenter", known({"goal_xy_m", "success_radius_m", "reach_weight"}));
  const std::vector<double> goal = config.numbers(rc + "goal_xy_m", 2, -2.0, 2.0);
  c->recenter.goal_xy_m = {goal[0], goal[1]};
  c->recenter.success_radius_m = config.number(rc + "success_radius_m", 0.001, 1.0);
  c->recenter.reach_weight = config.number(rc + "reach_weight", 0.0, 100.0);

  const std::string pu = "tasks.pickup.";
  config.check_keys(
      "tasks.pickup",
      known({"goal_z_m", "reach_weight", "xy_weight", "z_weight", "small_bonus_z_m", "small_bonus",
             "small_bonus_near_m", "big_bonus_z_m", "big_bonus", "big_bonus_near_m",
             "table_clear_z_m", "table_clear_weight", "success_z_m"}));
  c->pickup.goal_z_m = config.number(pu + "goal_z_m", 0.0, 1.0);
  c->pickup.reach_weight = config.number(pu + "reach_weight", 0.0, 100.0);
  c->pickup.xy_weight = config.number(pu + "xy_weight", 0.0, 100.0);
  c->pickup.z_weight = config.number(pu + "z_weight", 0.0, 100.0);
  c->pickup.small_bonus_z_m = config.number(pu + "small_bonus_z_m", 0.0, 1.0);
  c->pickup.small_bonus = config.number(pu + "small_bonus", 0.0, 1000.0);
  c->pickup.small_bonus_near_m = config.number(pu + "small_bonus_near_m", 0.0, 2.0);
  c->pickup.big_bonus_z_m = config.number(pu + "big_bonus_z_m", 0.0, 1.0);
  c->pickup.big_bonus = config.number(pu + "big_bonus", 0.0, 1000.0);
  c->pickup.big_bonus_near_m = config.number(pu + "big_bonus_near_m", 0.0, 2.0);
  c->pickup.table_clear_z_m = config.number(pu + "table_clear_z_m", 0.0, 1.0);
  c->pickup.table_clear_weight = config.number(pu + "table_clear_weight", 0.0, 100.0);
  c->pickup.success_z_m = config.number(pu + "success_z_m", 0.0, 1.0);
  if (c->pickup.big_bonus_z_m < c->pickup.small_bonus_z_m) {
    config.fail(
        pu + "big_bonus_z_m", json_number(c->pickup.big_bonus_z_m),
        "must be >= tasks.pickup.small_bonus_z_m = " + json_number(c->pickup.small_bonus_z_m));
  }

  const std::string fu = "tasks.flip_up.";
  config.check_keys("tasks.flip_up",
                    known({"target_m", "palm_up_wrist_x_rad", "wrist_weight", "position_weight",
                           "wrist_bonus_rad", "wrist_bonus", "lifted_bonus", "big_bonus_m",
                           "big_bonus", "drop_penalty", "success_wrist_rad"}));
  const std::vector<double> flip_target = config.numbers(fu + "target_m", 3, -2.0, 2.0);
  c->flip_up.target_m = {flip_target[0], flip_target[1], flip_target[2]};
  c->flip_up.palm_up_wrist_x_rad = config.number(fu + "palm_up_wrist_x_rad", -4.0, 4.0);
  c->flip_up.wrist_weight = config.number(fu + "wrist_weight", 0.0, 100.0);
  c->flip_up.position_weight = config.number(fu + "position_weight", 0.0, 100.0);
  c->flip_up.wrist_bonus_rad = config.number(fu + "wrist_bonus_rad", 0.0, 3.2);
  c->flip_up.wrist_bonus = config.number(fu + "wrist_bonus", 0.0, 1000.0);
  c->flip_up.lifted_bonus = config.number(fu + "lifted_bonus", 0.0, 1000.0);
  c->flip_up.big_bonus_m = config.number(fu + "big_bonus_m", 0.0, 2.0);
  c->flip_up.big_bonus = config.number(fu + "big_bonus", 0.0, 1000.0);
  c->flip_up.drop_penalty = config.number(fu + "drop_penalty", 0.0, 1000.0);
  c->flip_up.success_wrist_rad = config.number(fu + "success_wrist_rad", 0.001, 3.2);

  const std::string bi = "tasks.bulb_insertion.";
  config.check_keys("tasks.bulb_insertion",
                    known({"seat_offset_m", "xy_weight", "z_weight", "upright_weight",
                           "small_bonus_xy_m", "small_bonus", "big_bonus_m", "big_bonus",
                           "drop_penalty", "success_xy_m", "success_z_m", "success_tilt_rad"}));
  c->insertion.seat_offset_m = config.number(bi + "seat_offset_m", -0.5, 0.5);
  c->insertion.xy_weight = config.number(bi + "xy_weight", 0.0, 100.0);
  c->insertion.z_weight = config.number(bi + "z_weight", 0.0, 100.0);
  c->insertion.upright_weight = config.number(bi + "upright_weight", 0.0, 100.0);
  c->insertion.small_bonus_xy_m = config.number(bi + "small_bonus_xy_m", 0.0, 2.0);
  c->insertion.small_bonus = config.number(bi + "small_bonus", 0.0, 1000.0);
  c->insertion.big_bonus_m = config.number(bi + "big_bonus_m", 0.0, 2.0);
  c->insertion.big_bonus = config.number(bi + "big_bonus", 0.0, 1000.0);
  c->insertion.drop_penalty = config.number(bi + "drop_penalty", 0.0, 1000.0);
  c->insertion.success_xy_m = config.number(bi + "success_xy_m", 0.0001, 0.5);
  c->insertion.success_z_m = config.number(bi + "success_z_m", 0.0001, 0.5);
  c->insertion.success_tilt_rad = config.number(bi + "success_tilt_rad", 0.001, 3.2);

  config.check_keys("tasks.perturb", common);

  config.finish();
  set_constants_json(config.constants_json());
  c_ = std::move(c);
}

std::vector<std::string> LightbulbFamily::columns() const {
  return {"obj_x",       "obj_y",  "obj_z",  "obj_rot_x", "obj_rot_y", "obj_rot_z",
          "wrist_rot_x", "hand_x", "hand_y", "hand_z",    "prev_task"};
}

double LightbulbFamily::wrist_error_rad(const TaskState& s) const {
  return std::abs(wrap_angle(s.wrist_rot_x_rad - c_->flip_up.palm_up_wrist_x_rad));
}

double LightbulbFamily::tilt_rad(const TaskState& s) {
  // World z of the bulb's z axis: R22 of R = Rz(c) Ry(b) Rx(a) = cos(a) cos(b).
  const double up = std::cos(s.obj_rot_rad[0]) * std::cos(s.obj_rot_rad[1]);
  return std::acos(std::clamp(up, -1.0, 1.0));
}

std::array<double, 3> LightbulbFamily::seated_m() const {
  return {c_->socket_mouth_m[0], c_->socket_mouth_m[1],
          c_->socket_mouth_m[2] + c_->insertion.seat_offset_m};
}

double LightbulbFamily::reward(int task, const TaskState& s) const {
  task_name(task);  // throws for a task outside the family
  const Constants& c = *c_;
  const std::array<double, 3>& p = s.obj_pos_m;
  const double reach = norm3(s.hand_pos_m, p);
  const double xy_to_goal = norm2(p[0] - c.recenter.goal_xy_m[0], p[1] - c.recenter.goal_xy_m[1]);
  const bool lifted = p[2] > c.lifted_z_m;
  switch (static_cast<Task>(task)) {
    case kRecenter: return -c.recenter.reach_weight * reach - xy_to_goal;
    case kPickup: {
      const std::array<double, 3> goal = {c.recenter.goal_xy_m[0], c.recenter.goal_xy_m[1],
                                          c.pickup.goal_z_m};
      const double d = norm3(p, goal);
      double r = -c.pickup.reach_weight * reach - c.pickup.xy_weight * xy_to_goal -
                 c.pickup.z_weight * std::abs(p[2] - c.pickup.goal_z_m);
      if (p[2] > c.pickup.small_bonus_z_m) {
        r += c.pickup.small_bonus * (1 + indicator(d < c.pickup.small_bonus_near_m));
      }
      if (p[2] > c.pickup.big_bonus_z_m) {
        r += c.pickup.big_bonus * (1 + indicator(d < c.pickup.big_bonus_near_m));
      }
      r -= c.pickup.table_clear_weight * indicator(s.hand_pos_m[2] < c.pickup.table_clear_z_m);
      return r;
    }
    case kFlipUp: {
      const double wrist = wrist_error_rad(s);
      const double d = norm3(p, c.flip_up.target_m);
      const bool wrist_ok = wrist < c.flip_up.wrist_bonus_rad;
      return -c.flip_up.wrist_weight * wrist - c.flip_up.position_weight * d +
             c.flip_up.wrist_bonus * indicator(wrist_ok) +
             c.flip_up.lifted_bonus * indicator(lifted) +
             c.flip_up.big_bonus * indicator(wrist_ok && d < c.flip_up.big_bonus_m) -
             c.flip_up.drop_penalty * indicator(!lifted);
    }
    case kBulbInsertion: {
      const std::array<double, 3> seat = seated_m();
      const double xy = norm2(p[0] - seat[0], p[1] - seat[1]);
      const bool near_xy = xy < c.insertion.small_bonus_xy_m;
      return -c.insertion.xy_weight * xy - c.insertion.z_weight * std::abs(p[2] - seat[2]) -
             c.insertion.upright_weight * tilt_rad(s) +
             c.insertion.small_bonus * indicator(near_xy) +
             c.insertion.big_bonus *
                 indicator(near_xy && norm3(p, seat) < c.insertion.big_bonus_m) -
             c.insertion.drop_penalty * indicator(!lifted);
    }
    case kPerturb: return 0.0;  // novelty (RND) is the trainer's
  }
  return 0.0;
}

bool LightbulbFamily::success(int task, const TaskState& s) const {
  task_name(task);  // throws for a task outside the family
  if (!s.object_valid) return false;
  const Constants& c = *c_;
  const std::array<double, 3>& p = s.obj_pos_m;
  switch (static_cast<Task>(task)) {
    case kRecenter:
      return norm2(p[0] - c.recenter.goal_xy_m[0], p[1] - c.recenter.goal_xy_m[1]) <
             c.recenter.success_radius_m;
    case kPickup: return p[2] > c.pickup.success_z_m;
    case kFlipUp: return p[2] > c.lifted_z_m && wrist_error_rad(s) < c.flip_up.success_wrist_rad;
    case kBulbInsertion: {
      const std::array<double, 3> seat = seated_m();
      return norm2(p[0] - seat[0], p[1] - seat[1]) < c.insertion.success_xy_m &&
             std::abs(p[2] - seat[2]) < c.insertion.success_z_m &&
             tilt_rad(s) < c.insertion.success_tilt_rad;
    }
    case kPerturb: return false;
  }
  return false;
}

int LightbulbFamily::select(const TaskState& s) const {
  const Constants& c = *c_;
  const int prev = s.prev_task.empty() ? -1 : task_index(s.prev_task);
  const std::array<double, 3>& p = s.obj_pos_m;
  // A lost object (stale pose) is treated as one far from the goal on the table; a seated bulb
  // as one to be brought back (see the file comment).
  const bool on_table = !s.object_valid || p[2] <= c.lifted_z_m;
  if (on_table || success(kBulbInsertion, s)) {
    if (s.object_valid && on_table && success(kRecenter, s)) return kPickup;
    return prev == kRecenter ? kPerturb : kRecenter;
  }
  return wrist_error_rad(s) <= c.flip_up.success_wrist_rad ? kBulbInsertion : kFlipUp;
}

std::unique_ptr<TaskFamily> make_lightbulb_family(const std::string& yaml_path) {
  FamilyConfig config(yaml_path);
  return std::make_unique<LightbulbFamily>(config);
}

}  // namespace mtrf::host
