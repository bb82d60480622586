// The pincer-drawer family (pincer_family.hpp). The paper's appendix B names the tasks and the
// cyclic graph. It gives no reward formulas, and the released code has no pincer environment.
// The rewards follow appendix A's form (negative distances plus a success bonus), each with a
// gripper-to-object term:
//   grasp        -w_reach approach(g, puck) - w_jaws |opening - wanted(|g - puck|)|
//                + bonus [success]
//   fill_drawer  -w_reach |g - puck| - w_puck route(puck) - w_drawer drawer_open + bonus [success]
//   pull_open    -w_reach post_approach(g, handle) - w_jaws |opening - wanted(|g - handle|)|
//                + w_open drawer_open + bonus [success]
// with g the grasp point (xy), wanted(d) = the closed end of the opening range within near_m of
// the object, the open end farther away (arrive open, close on it), distances in metres and the
// opening in radians. approach(g, puck): the way the grasp point still has to go to take the
// puck between the jaws, which open toward +y, going round the puck (approach_m below): from
// behind the puck (g within approach_lane_m of its x and not more than that ahead of its
// centre) straight to it; from anywhere else to the point B approach_back_m behind it first,
// then in, passing the puck at approach_side_m beside it (the palm's half width and the puck's
// radius) and approach_ahead_m ahead of it (where the palm clears it). With the straight distance, a gripper coming from
// ahead of the puck was paid for pushing it with the palm: reset-free, the pucks ended against
// the walls; with the way to B alone, a gripper ahead of a puck against the front wall was paid
// most for staying just short of touching it; with a lane ending at the puck's centre, the way
// jumped by 0.4 m just past the goal, and no policy came within 1.5 cm of the puck.
// Success: grasp: the puck's centre within grasp_radius_m of g and the opening below
// grasp_opening_max_rad (closed on it: a puck between the jaws stops them at 0.4 rad);
// fill_drawer: the puck's centre inside the closed drawer's interior and the drawer closed
// (drawer_open < closed_tolerance_m); pull_open: drawer_open > open_success_m.
// route(puck): how far the puck still has to go into the closed drawer by the shortest way the
// drawer's walls leave open (route_m below): a puck beside the drawer goes round the front end of
// its left side wall to the mouth first. With the straight distance (or any way whose length
// falls as the puck nears the drawer's x), pressing the puck against the outside of the side
// wall paid: reset-free, the fill phases ended with the puck there.
// Selection (the cycle grasp -> fill_drawer -> pull_open -> grasp): success moves on; failure
// repeats, except that grasp hands over to fill_drawer when the puck is already in the drawer,
// and fill_drawer and pull_open go back to grasp (fill_drawer if it is held) when the puck is
// neither held nor in the drawer: pull_open is the task of a drawer with the puck inside, and
// repeated from a state it never starts from in the cycle (the puck thrown out of the drawer as
// it was pulled), its policy can stay stuck there for as long as the run lasts.
#include "mtrf/host/family/pincer_family.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mtrf/host/family/family_config.hpp"
#include "mtrf/host/family/hand_arm_family.hpp"

namespace mtrf::host {
namespace {

enum PincerTask : int { kGrasp = 0, kFillDrawer, kPullOpen };

TaskGraph pincer_graph() {
  return TaskGraph({"grasp", "fill_drawer", "pull_open"}, {{kGrasp, kGrasp},
                                                           {kGrasp, kFillDrawer},
                                                           {kFillDrawer, kFillDrawer},
                                                           {kFillDrawer, kPullOpen},
                                                           {kFillDrawer, kGrasp},
                                                           {kPullOpen, kPullOpen},
                                                           {kPullOpen, kGrasp}});
}

const std::vector<std::string>& pincer_groups() {
  static const std::vector<std::string> names = {"gantry", "jaws"};  // config/robots/pincer.yaml
  return names;
}

using Xy = std::array<double, 2>;

double distance(Xy a, Xy b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

class PincerFamily final : public TaskFamily {
 public:
  static constexpr int kJoints = 3;  // x_drive, y_drive, pincer
  static constexpr int kObsDim = 18;
  static constexpr int kActDim = 3;
  static constexpr int kGantryBit = 0;
  static constexpr int kJawsBit = 1;

  explicit PincerFamily(FamilyConfig& config) : TaskFamily("pincer", pincer_graph()) {
    robot_file_ = config.text("robot_file");
    scene_file_ = config.text("scene_file");
    drive_m_per_rad_ = config.number("drive.m_per_rad", 1e-3, 1.0);
    max_step_m_ = config.number("action.max_step_m", 0.0, 0.1);
    reach_m_ = {config.interval("action.reach_x_m", -1.0, 1.0),
                config.interval("action.reach_y_m", -1.0, 1.0)};
    opening_range_rad_ = config.interval("action.opening_range_rad", 0.0, 2.0);
    max_opening_step_rad_ = config.number("action.max_opening_step_rad", 0.0, 2.0);
    scale_per_m_ = config.number("observation.offset_scale_per_m", 0.1, 1000.0);

    const std::vector<double> closed = config.numbers("drawer.closed_xy_m", 2, -1.0, 1.0);
    interior_closed_ = {closed[0], closed[1]};
    const std::vector<double> half = config.numbers("drawer.interior_half_size_m", 2, 0.0, 0.5);
    interior_half_ = {half[0], half[1]};
    const std::vector<double> handle = config.numbers("drawer.handle_closed_xy_m", 2, -1.0, 1.0);
    handle_closed_ = {handle[0], handle[1]};
    const std::vector<double> corner =
        config.numbers("drawer.side_front_corner_closed_xy_m", 2, -1.0, 1.0);
    side_corner_closed_ = {corner[0], corner[1]};
    puck_radius_m_ = config.number("puck_radius_m", 0.001, 0.2);

    const std::string g = "tasks.grasp.";
    grasp_w_reach_ = config.number(g + "reach_weight", 0.0, 100.0);
    grasp_w_jaws_ = config.number(g + "jaws_weight", 0.0, 100.0);
    grasp_near_m_ = config.number(g + "near_m", 0.0, 0.2);
    grasp_approach_back_m_ = config.number(g + "approach_back_m", 0.0, 0.2);
    grasp_approach_lane_m_ = config.number(g + "approach_lane_m", 0.0, 0.1);
    grasp_approach_side_m_ = config.number(g + "approach_side_m", grasp_approach_lane_m_, 0.2);
    grasp_approach_ahead_m_ = config.number(g + "approach_ahead_m", 0.0, 0.2);
    grasp_radius_m_ = config.number(g + "grasp_radius_m", 0.0, 0.2);
    grasp_opening_max_rad_ = config.number(g + "grasp_opening_max_rad", 0.0, 2.0);
    grasp_bonus_ = config.number(g + "success_bonus", 0.0, 1000.0);

    const std::string f = "tasks.fill_drawer.";
    fill_w_reach_ = config.number(f + "reach_weight", 0.0, 100.0);
    fill_w_puck_ = config.number(f + "puck_weight", 0.0, 100.0);
    fill_w_drawer_ = config.number(f + "drawer_weight", 0.0, 100.0);
    fill_lane_half_width_m_ = config.number(f + "lane_half_width_m", 0.0, interior_half_[0]);
    fill_mouth_margin_m_ = config.number(f + "mouth_margin_m", 0.0, 0.5);
    closed_tolerance_m_ = config.number(f + "closed_tolerance_m", 0.0, 0.5);
    fill_bonus_ = config.number(f + "success_bonus", 0.0, 1000.0);

    const std::string p = "tasks.pull_open.";
    pull_w_reach_ = config.number(p + "reach_weight", 0.0, 100.0);
    pull_w_jaws_ = config.number(p + "jaws_weight", 0.0, 100.0);
    pull_near_m_ = config.number(p + "near_m", 0.0, 0.2);
    pull_approach_back_m_ = config.number(p + "approach_back_m", 0.0, 0.2);
    pull_approach_lane_m_ = config.number(p + "approach_lane_m", 0.0, 0.1);
    pull_w_open_ = config.number(p + "open_weight", 0.0, 1000.0);
    open_success_m_ = config.number(p + "open_success_m", 0.0, 1.0);
    pull_bonus_ = config.number(p + "success_bonus", 0.0, 1000.0);

    for (const std::string& task : graph().tasks()) {
      boxes_.push_back(read_action_box(config, task, kActDim, pincer_groups()));
    }
    config.check_keys("tasks", graph().tasks());
    config.finish();
    constants_json_ = config.constants_json();
  }

  std::string robot_file() const override { return robot_file_; }
  std::string scene_file() const override { return scene_file_; }
  std::vector<std::string> columns() const override {
    return {"obj_x",  "obj_y",   "obj_z",       "hand_x",   "hand_y",
            "hand_z", "hand_q0", "drawer_open", "prev_task"};
  }
  std::string constants_json() const override { return constants_json_; }
  int obs_dim() const override { return kObsDim; }
  int act_dim() const override { return kActDim; }
  int forward_task() const override { return kFillDrawer; }
  bool is_perturbation(int /*task*/) const override { return false; }

  void features(const TaskState& s, std::span<float> out) const override {
    if (out.size() != static_cast<std::size_t>(kObsDim) || s.hand_q_rad.size() != 1) {
      throw FamilyError(
          "family 'pincer': features needs 18 values and a state with the jaws' opening");
    }
    std::size_t k = 0;
    auto put = [&](double v) { out[k++] = static_cast<float>(v); };
    // Lengths in decimetres at the network's input (observation.offset_scale_per_m): the
    // centimetres a grasp needs are then tenths, as the opening's radians are.
    auto put_xy = [&](Xy v) {
      put(scale_per_m_ * v[0]);
      put(scale_per_m_ * v[1]);
    };
    const Xy grasp = grasp_xy(s), puck = puck_xy(s), handle = handle_xy(s);
    put_xy(grasp);
    put_xy({puck[0] - grasp[0], puck[1] - grasp[1]});
    put_xy({handle[0] - grasp[0], handle[1] - grasp[1]});
    put_xy({interior_closed_[0] - puck[0], interior_closed_[1] - puck[1]});
    put_xy(puck);
    put(scale_per_m_ * s.drawer_open_m);
    put(s.hand_q_rad[0]);
    // The velocities: a move may not have settled by the next observation (absent in CSV
    // states: zeros). The carriages' in the same scaled metres, the jaws' in rad/s.
    auto qd = [&](std::size_t j) {
      return j < s.joint_qd_rad_s.size() ? s.joint_qd_rad_s[j] : 0.0;
    };
    put(scale_per_m_ * drive_m_per_rad_ * qd(0));
    put(scale_per_m_ * drive_m_per_rad_ * qd(1));
    put(qd(2));
    for (std::size_t i = 0; i < static_cast<std::size_t>(kActDim); ++i) {
      put(i < s.prev_action.size() ? s.prev_action[i] : 0.0);
    }
  }

  TaskState state(const observation_t& obs, const SceneBodies& bodies) const override {
    check_joint_count(obs);
    TaskState s;
    s.obj_pos_m = {obs.object_pos[0], obs.object_pos[1], obs.object_pos[2]};
    s.obj_rot_rad = quat_to_euler_xyz(obs.object_quat);
    s.hand_pos_m = {obs.ee_pos[0], obs.ee_pos[1], obs.ee_pos[2]};
    s.hand_q_rad = {obs.q[2]};
    s.joint_qd_rad_s.assign(obs.qd.begin(), obs.qd.end());
    // Without the drawer's pose the state is incomplete: never learned from (like a stale object).
    s.drawer_open_m = bodies.drawer_valid ? interior_closed_[1] - bodies.drawer_pos_m[1] : 0.0;
    s.object_valid = obs.object_valid && bodies.drawer_valid;
    return s;
  }

  double reward(int task, const TaskState& s) const override {
    const double opening = s.hand_q_rad.empty() ? 0.0 : s.hand_q_rad[0];
    const Xy grasp = grasp_xy(s), puck = puck_xy(s);
    const double bonus = success(task, s) ? 1.0 : 0.0;
    switch (task) {
      case kGrasp: {
        const double d = distance(grasp, puck);
        return -grasp_w_reach_ * approach_m(grasp, puck) -
               grasp_w_jaws_ * std::abs(opening - wanted(d, grasp_near_m_)) + grasp_bonus_ * bonus;
      }
      case kFillDrawer:
        return -fill_w_reach_ * distance(grasp, puck) - fill_w_puck_ * route_m(s) -
               fill_w_drawer_ * std::max(0.0, s.drawer_open_m) + fill_bonus_ * bonus;
      case kPullOpen: {
        const double d = distance(grasp, handle_xy(s));
        return -pull_w_reach_ * post_approach_m(grasp, s) -
               pull_w_jaws_ * std::abs(opening - wanted(d, pull_near_m_)) +
               pull_w_open_ * s.drawer_open_m + pull_bonus_ * bonus;
      }
      default: break;
    }
    throw FamilyError("family 'pincer': no task " + std::to_string(task));
  }

  bool success(int task, const TaskState& s) const override {
    if (!s.object_valid) return false;
    switch (task) {
      case kGrasp: return held(s);
      case kFillDrawer: return puck_in_interior(s, 0.0) && s.drawer_open_m < closed_tolerance_m_;
      case kPullOpen: return s.drawer_open_m > open_success_m_;
      default: break;
    }
    throw FamilyError("family 'pincer': no task " + std::to_string(task));
  }

  int select(const TaskState& s) const override {
    const int prev = s.prev_task.empty() ? -1 : task_index(s.prev_task);
    const bool in_drawer = puck_in_interior(s, s.drawer_open_m);
    switch (prev) {
      case kGrasp: return held(s) || in_drawer ? kFillDrawer : kGrasp;
      case kFillDrawer:
        if (success(kFillDrawer, s)) return kPullOpen;
        return held(s) || in_drawer ? kFillDrawer : kGrasp;
      case kPullOpen:
        if (success(kPullOpen, s)) return kGrasp;
        if (in_drawer) return kPullOpen;
        return held(s) ? kFillDrawer : kGrasp;  // the puck left the drawer: put it back first
      default: break;
    }
    // First phase: start where the state is in the cycle.
    if (success(kFillDrawer, s)) return kPullOpen;
    return held(s) || in_drawer ? kFillDrawer : kGrasp;
  }

  const ActionBox& action_box(int task) const override {
    if (task < 0 || task >= num_tasks()) {
      throw FamilyError("family 'pincer': no task " + std::to_string(task));
    }
    return boxes_[static_cast<std::size_t>(task)];
  }

  action_t action(int task, const observation_t& obs, std::span<const float> a,
                  int /*phase_step*/) const override {
    check_joint_count(obs);
    const ActionBox& box = action_box(task);
    if (a.size() != static_cast<std::size_t>(kActDim)) {
      throw FamilyError("family 'pincer': action needs 3 values, got " + std::to_string(a.size()));
    }
    double u[kActDim];
    scale_to_box(box, a, u);
    const bool gantry = (box.enable_mask & (1 << kGantryBit)) != 0;
    const bool jaws = (box.enable_mask & (1 << kJawsBit)) != 0;
    action_t out{};
    // Every joint is commanded directly (config/robots/pincer.yaml: all of kind hand), in the
    // robot's order. A drive's target is the grasp point's measured place along its axis plus at
    // most max_step_m, kept inside action.reach_*_m, as a motor angle (drive.m_per_rad).
    out.n_hand = kJoints;
    out.hand_q_target.resize(kJoints);
    for (std::size_t j = 0; j < 2; ++j) {
      const double step_m = gantry ? max_step_m_ * u[j] : 0.0;
      const double goal_m =
          std::clamp(obs.q[j] * drive_m_per_rad_ + step_m, reach_m_[j][0], reach_m_[j][1]);
      out.hand_q_target[j] = gantry ? goal_m / drive_m_per_rad_ : obs.q[j];
    }
    out.hand_q_target[2] = jaws ? opening_target(obs.q[2], u[2]) : obs.q[2];
    // No joint follows the end-effector target (the robot has no joint of kind arm): it is the
    // measured pose, which keeps the controller's workspace clamp quiet.
    std::copy(std::begin(obs.ee_pos), std::end(obs.ee_pos), out.ee_pos_target);
    std::copy(std::begin(obs.ee_quat), std::end(obs.ee_quat), out.ee_quat_target);
    out.enable_mask = box.enable_mask;
    return out;
  }

 private:
  void check_joint_count(const observation_t& obs) const {
    if (obs.n_joints != kJoints || obs.q.size() != static_cast<std::size_t>(kJoints)) {
      throw FamilyError("family 'pincer': observation has " + std::to_string(obs.n_joints) +
                        " joints, the robot " + robot_file_ +
                        " has 3 (x_drive, y_drive, pincer): wrong robot for this family?");
    }
  }
  // The opening target: u = -1 closed .. +1 open across opening_range_rad, at most
  // max_opening_step_rad from the measured opening (a finger freed from a contact with its target
  // far away would overshoot).
  double opening_target(double measured_rad, double u) const {
    const double lo = opening_range_rad_[0], hi = opening_range_rad_[1];
    const double wanted_rad = lo + 0.5 * (u + 1.0) * (hi - lo);
    return std::clamp(wanted_rad, measured_rad - max_opening_step_rad_,
                      measured_rad + max_opening_step_rad_);
  }
  // The opening the jaws' term pays for at distance d from the object: closed within near_m,
  // open beyond.
  double wanted(double d, double near_m) const {
    return d <= near_m ? opening_range_rad_[0] : opening_range_rad_[1];
  }
  // The grasp point's way to the puck (the file's header). In the lane (|x - puck x| within
  // lane, not more than lane ahead of the puck's centre, where the palm stops it anyway) straight
  // to the puck: smooth at the goal. Elsewhere by B: from behind B straight to it; from beside
  // the band |x - puck x| < side (behind its top edge, puck y + ahead) by the band's bottom
  // corner C on that side; from ahead of the puck inside the band (where moving toward it is
  // pushing it with the palm, and must not pay) by the top corner on the nearer side, then down
  // the side to C; from inside the band behind the puck (the fingers at its flank) straight to
  // B. Corners outside the reach (a puck against a side wall) are not used.
  double approach_m(Xy g, Xy puck) const {
    const double back = grasp_approach_back_m_, side = grasp_approach_side_m_;
    const double lane = grasp_approach_lane_m_, dx = g[0] - puck[0];
    if (std::abs(dx) <= lane && g[1] <= puck[1] + lane) return distance(g, puck);
    const Xy behind = {puck[0], puck[1] - back};
    if (g[1] <= behind[1]) return distance(g, behind) + back;
    if (std::abs(dx) >= side) {
      return distance(g, {puck[0] + std::copysign(side, dx), behind[1]}) + side + back;
    }
    if (g[1] <= puck[1] + lane) return distance(g, behind) + back;
    const double top_y = puck[1] + grasp_approach_ahead_m_;
    double best = std::numeric_limits<double>::infinity();
    for (const double sign : {-1.0, 1.0}) {
      const double corner_x = puck[0] + sign * side;
      if (corner_x < reach_m_[0][0] || corner_x > reach_m_[0][1]) continue;
      best = std::min(best, distance(g, {corner_x, top_y}) + (top_y - behind[1]));
    }
    return best + side + back;
  }
  // The grasp point's way to the handle post, which the jaws close on from behind (-y): in the
  // lane behind the post (within approach_lane_m of its x, not more than that ahead of it)
  // straight to it; from anywhere else by the point B approach_back_m behind it; from over the
  // drawer (within its interior's x, behind its mouth point M: where fill_drawer leaves the
  // gripper) out by M first, then to B. With the straight distance, a gripper over the drawer
  // pressed toward the handle against the puck lying by the drawer's right wall, and paid.
  double post_approach_m(Xy g, const TaskState& s) const {
    const Xy post = handle_xy(s);
    const double lane = pull_approach_lane_m_, back = pull_approach_back_m_;
    if (std::abs(g[0] - post[0]) <= lane && g[1] <= post[1] + lane) return distance(g, post);
    const Xy behind = {post[0], post[1] - back};
    const Xy mouth = mouth_xy(s);
    if (std::abs(g[0] - mouth[0]) <= interior_half_[0] && g[1] > mouth[1])
      return distance(g, mouth) + distance(mouth, behind) + back;
    return distance(g, behind) + back;
  }
  // M: the middle of the drawer's open front, fill_drawer's mouth_margin_m in front of it.
  Xy mouth_xy(const TaskState& s) const {
    return {interior_closed_[0], interior_now(s)[1] - interior_half_[1] - fill_mouth_margin_m_};
  }
  static Xy grasp_xy(const TaskState& s) { return {s.hand_pos_m[0], s.hand_pos_m[1]}; }
  static Xy puck_xy(const TaskState& s) { return {s.obj_pos_m[0], s.obj_pos_m[1]}; }
  // The drawer slides along -y as it opens.
  Xy handle_xy(const TaskState& s) const {
    return {handle_closed_[0], handle_closed_[1] - s.drawer_open_m};
  }
  Xy interior_now(const TaskState& s) const {
    return {interior_closed_[0], interior_closed_[1] - s.drawer_open_m};
  }
  bool held(const TaskState& s) const {
    return distance(grasp_xy(s), puck_xy(s)) < grasp_radius_m_ && !s.hand_q_rad.empty() &&
           s.hand_q_rad[0] < grasp_opening_max_rad_;
  }
  // The puck's centre inside the drawer's interior with the drawer open_m open.
  bool puck_in_interior(const TaskState& s, double open_m) const {
    return std::abs(s.obj_pos_m[0] - interior_closed_[0]) < interior_half_[0] &&
           std::abs(s.obj_pos_m[1] - (interior_closed_[1] - open_m)) < interior_half_[1];
  }
  // How far the puck still has to go into the closed drawer by the shortest way its walls leave
  // open. The lane is the strip |x - interior x| <= lane_half_width_m from the mouth point M (the
  // open front's middle, mouth_margin_m in front of it, where the drawer is now) on: from inside
  // it, or inside the interior, straight to the closed interior's centre; from beside the drawer
  // (left of the lane and behind the front end of the left side wall), to the point K where the
  // puck's centre clears that end (one puck radius left of the wall's outer face), then to M and
  // in; from in front of it, to M and in. Beside the drawer, the way to K shortens only as the
  // puck moves toward the wall's end: against the wall, only moving along it pays.
  double route_m(const TaskState& s) const {
    const Xy puck = puck_xy(s);
    const Xy mouth = mouth_xy(s);
    if (puck_in_interior(s, s.drawer_open_m) ||
        (std::abs(puck[0] - mouth[0]) <= fill_lane_half_width_m_ && puck[1] >= mouth[1])) {
      return distance(puck, interior_closed_);
    }
    const double in_from_mouth = distance(mouth, interior_closed_);
    const Xy corner = {side_corner_closed_[0] - puck_radius_m_,
                       side_corner_closed_[1] - s.drawer_open_m};
    if (puck[0] < mouth[0] - fill_lane_half_width_m_ && puck[1] > corner[1]) {
      return distance(puck, corner) + distance(corner, mouth) + in_from_mouth;
    }
    return distance(puck, mouth) + in_from_mouth;
  }

  std::string robot_file_, scene_file_, constants_json_;
  double drive_m_per_rad_ = 0.05, max_step_m_ = 0, max_opening_step_rad_ = 0, scale_per_m_ = 1;
  std::array<std::array<double, 2>, 2> reach_m_{};
  std::array<double, 2> opening_range_rad_{};
  Xy interior_closed_{}, interior_half_{}, handle_closed_{}, side_corner_closed_{};
  double puck_radius_m_ = 0;
  double grasp_w_reach_ = 0, grasp_w_jaws_ = 0, grasp_near_m_ = 0, grasp_radius_m_ = 0;
  double grasp_approach_back_m_ = 0, grasp_approach_lane_m_ = 0, grasp_approach_side_m_ = 0;
  double grasp_approach_ahead_m_ = 0;
  double grasp_opening_max_rad_ = 0, grasp_bonus_ = 0;
  double fill_w_reach_ = 0, fill_w_puck_ = 0, fill_w_drawer_ = 0, fill_lane_half_width_m_ = 0;
  double fill_mouth_margin_m_ = 0, closed_tolerance_m_ = 0, fill_bonus_ = 0;
  double pull_w_reach_ = 0, pull_w_jaws_ = 0, pull_near_m_ = 0, pull_w_open_ = 0;
  double pull_approach_back_m_ = 0, pull_approach_lane_m_ = 0;
  double open_success_m_ = 0, pull_bonus_ = 0;
  std::vector<ActionBox> boxes_;
};

}  // namespace

std::unique_ptr<TaskFamily> make_pincer_family(const std::string& yaml_path) {
  FamilyConfig config(yaml_path);
  return std::make_unique<PincerFamily>(config);
}

}  // namespace mtrf::host
