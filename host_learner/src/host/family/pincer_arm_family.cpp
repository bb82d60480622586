// The pincer-drawer family (pincer_arm_family.hpp). The paper's appendix B names the tasks and the
// cyclic graph; it gives no reward formulas and the released code has no pincer environment. The
// rewards below follow the released hand-arm rewards' style (negative distances plus a success
// bonus, r3l/r3l_envs/inhand_env/base.py) and are our choice:
//   grasp        -w_reach |grasp_xy - block_xy| - w_align |block across the pincer axis|
//                + w_close k(d) max(0, approach_opening_rad - opening) + bonus [success],
//                k(d) = clamp(2 - d / close_near_m, -1, 1): +1 within close_near_m of the block,
//                -1 from 3 close_near_m on;
//                grasp_xy = pincer site + grasp_offset_m along the pincer's axis (its yaw);
//                success: block within grasp_radius_m of grasp_xy and the opening below
//                grasp_opening_max_rad (closed on it). The offset and radius follow from the
//                finger geometry (pincer.yaml). The alignment term: with the site's xy distance
//                alone, every direction of approach paid the same, and approaching sideways
//                sweeps the block away with a finger (seen in training: the pincer chased the
//                block); the lateral offset pays for pointing the open pincer at the block, so
//                that moving forward along the axis closes the distance without touching it.
//                The approach term pays for arriving open: a closed pincer pushes the block
//                away instead of taking it between the fingers (seen in training: closed
//                policies that pushed the block 4-5 cm from the grasp point). Open at or
//                beyond approach_opening_rad, both terms are 0: entering the near zone open
//                costs nothing and closing there pays at once (with a penalty on any opening
//                near, -w_close opening, the policies learned to stay open just outside the
//                zone). approach_opening_rad 0 switches the opening terms off.
//   fill_drawer  -w_block route(block) - w_drawer drawer_open + bonus [success]; success: block
//                within fill_radius_m of the closed drawer's interior centre and the drawer
//                closed (drawer_open < closed_tolerance_m). route: how far the block still has to
//                go into the closed drawer by a way its walls leave open (block_route_m below).
//                With the straight distance, policies pressed the held block against the
//                outside of the drawer's side wall, 13 cm from the interior, for thousands of
//                steps (run J1, docs/experiments/README.md "The arm pincer's tuning rounds", sixth
//                round).
//   pull_open    -w_reach |hand_xy - handle_xy| + w_open drawer_open + bonus [success];
//                success: drawer_open > open_success_m.
// Every task's reward also pays -edge_weight per arm joint for being in the band of
// edge_band_rad at the edge of its range (action.*_range_rad), linearly from 0 at the band's
// inner side to the full weight at the edge: policies pushed joints onto their stops, where the
// action moves nothing, for thousands of steps (runs J1-K2, docs/experiments/README.md "The arm
// pincer's tuning rounds", sixth round). Selection function (the cycle grasp -> fill_drawer ->
// pull_open -> grasp): success moves on; failure repeats, except that grasp goes on to fill_drawer
// when the block is in the drawer, and fill_drawer goes back to grasp when the block is neither
// held nor in the drawer.
#include "mtrf/host/family/pincer_arm_family.hpp"

#include <algorithm>
#include <cmath>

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
  static const std::vector<std::string> names = {"arm", "pincer"};  // config/robots/pincer_arm.yaml
  return names;
}

class PincerArmFamily final : public TaskFamily {
 public:
  static constexpr int kJoints = 4;  // shoulder, elbow, wrist, pincer
  static constexpr int kObsDim = 18;
  static constexpr int kActDim = 4;
  static constexpr int kArmBit = 0;
  static constexpr int kPincerBit = 1;

  explicit PincerArmFamily(FamilyConfig& config) : TaskFamily("pincer_arm", pincer_graph()) {
    robot_file_ = config.text("robot_file");
    scene_file_ = config.text("scene_file");
    const std::vector<double> c = config.numbers("arena.center_m", 2, -5.0, 5.0);
    center_m_ = {c[0], c[1]};
    table_z_m_ = config.number("arena.table_z_m", -2.0, 2.0);
    opening_range_rad_ = config.interval("action.opening_range_rad", 0.0, 2.0);
    max_opening_step_rad_ = config.number("action.max_opening_step_rad", 0.0, 2.0);
    open_from_action_ = config.number("action.open_from_action", -0.99, 1.0);
    offset_scale_per_m_ = config.number("observation.offset_scale_per_m", 0.1, 1000.0);
    const std::vector<double> step = config.numbers("action.max_joint_step_rad", 3, 0.0, 0.5);
    std::copy(step.begin(), step.end(), max_joint_step_rad_.begin());
    arm_range_rad_ = {config.interval("action.shoulder_range_rad", -50.0, 50.0),
                      config.interval("action.elbow_range_rad", -M_PI, M_PI),
                      config.interval("action.wrist_range_rad", -M_PI, M_PI)};
    edge_band_rad_ = config.number("action.edge_band_rad", 0.0, 1.0);
    edge_weight_ = config.number("action.edge_weight", 0.0, 100.0);

    const std::vector<double> closed = config.numbers("drawer.closed_xy_m", 2, -1.0, 1.0);
    interior_closed_xy_ = {closed[0], closed[1]};
    const double yaw = config.number("drawer.axis_yaw_rad", -M_PI, M_PI);
    axis_ = {std::cos(yaw), std::sin(yaw)};
    const std::vector<double> half = config.numbers("drawer.interior_half_size_m", 2, 0.0, 1.0);
    interior_half_uv_ = {half[0], half[1]};
    const std::vector<double> handle = config.numbers("drawer.handle_uv_m", 2, -1.0, 1.0);
    handle_closed_xy_ = drawer_to_world(interior_closed_xy_, {handle[0], handle[1]});

    const std::string g = "tasks.grasp.";
    grasp_w_reach_ = config.number(g + "reach_weight", 0.0, 100.0);
    grasp_w_align_ = config.number(g + "align_weight", 0.0, 100.0);
    grasp_w_close_ = config.number(g + "close_weight", 0.0, 100.0);
    grasp_w_far_close_ = config.number(g + "far_close_weight", 0.0, 100.0);
    grasp_close_near_m_ = config.number(g + "close_near_m", 0.0, 1.0);
    grasp_approach_opening_rad_ = config.number(g + "approach_opening_rad", 0.0, 2.0);
    grasp_offset_m_ = config.number(g + "grasp_offset_m", 0.0, 0.1);
    grasp_radius_m_ = config.number(g + "grasp_radius_m", 0.0, 1.0);
    grasp_opening_max_rad_ = config.number(g + "grasp_opening_max_rad", 0.0, 2.0);
    grasp_bonus_ = config.number(g + "success_bonus", 0.0, 1000.0);

    const std::string f = "tasks.fill_drawer.";
    fill_w_block_ = config.number(f + "block_weight", 0.0, 100.0);
    fill_w_drawer_ = config.number(f + "drawer_weight", 0.0, 100.0);
    fill_radius_m_ = config.number(f + "fill_radius_m", 0.0, 1.0);
    fill_mouth_margin_m_ = config.number(f + "mouth_margin_m", 0.0, 0.5);
    fill_lane_half_width_m_ = config.number(f + "lane_half_width_m", 0.0, interior_half_uv_[1]);
    closed_tolerance_m_ = config.number(f + "closed_tolerance_m", 0.0, 1.0);
    fill_bonus_ = config.number(f + "success_bonus", 0.0, 1000.0);

    const std::string p = "tasks.pull_open.";
    pull_w_reach_ = config.number(p + "reach_weight", 0.0, 100.0);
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
    return {"obj_x",  "obj_y",       "obj_z",   "hand_x",      "hand_y",
            "hand_z", "wrist_rot_x", "hand_q0", "drawer_open", "prev_task"};
  }
  std::string constants_json() const override { return constants_json_; }
  int obs_dim() const override { return kObsDim; }
  int act_dim() const override { return kActDim; }
  int forward_task() const override { return kFillDrawer; }
  bool is_perturbation(int /*task*/) const override { return false; }

  void features(const TaskState& s, std::span<float> out) const override {
    if (out.size() != static_cast<std::size_t>(kObsDim) || s.hand_q_rad.size() != 4) {
      throw FamilyError(
          "family 'pincer_arm': features needs 18 values and a state with 4 joints (opening, "
          "shoulder, elbow, wrist)");
    }
    // Nothing here changes when the whole scene turns about the base: no world position or yaw,
    // no shoulder angle. Every goal is seen from the pincer (ahead along its axis, to its left),
    // so a grasp learned at one place is the same features and the same action wherever the
    // block lies. With world positions and the shoulder angle as well, a policy that had learned
    // to grasp the block at one place did not reach it 60 degrees round (runs X1, X2:
    // docs/experiments/README.md "The arm pincer's tuning rounds", seventh round).
    std::size_t k = 0;
    auto put = [&](double v) { out[k++] = static_cast<float>(v); };
    // Offsets (the goals relative to the pincer, the block's distance from the base, the
    // drawer's opening) scaled to order 1 (pincer.yaml observation.offset_scale_per_m): in metres,
    // the centimetres a grasp needs are 0.01 at the network's input.
    const double scale = offset_scale_per_m_;
    const double yaw = s.wrist_rot_x_rad;
    const auto grasp = grasp_xy(s);
    const auto handle = handle_xy(s);
    put(scale * s.obj_pos_m[2]);
    put(scale * std::hypot(s.obj_pos_m[0], s.obj_pos_m[1]));  // the base is the arena's centre
    put(s.hand_q_rad[0]);
    put(scale * s.drawer_open_m);
    // The arm's shape: elbow and wrist (the shoulder only turns the whole).
    for (std::size_t j = 2; j < 4; ++j) put(s.hand_q_rad[j]);
    // The velocities: an action's move takes more than one policy step to finish (the limiter's
    // jerk and acceleration limits, PD tracking), so without them the next state is not a
    // function of this state and action (measured: a step's action correlated more with the next
    // step's motion than with its own). Absent in CSV states: zeros.
    for (std::size_t j = 0; j < 4; ++j) {
      put(j < s.joint_qd_rad_s.size() ? s.joint_qd_rad_s[j] : 0.0);
    }
    // The offset from `from` to `to` in the pincer's frame, scaled.
    auto put_seen = [&](std::array<double, 2> from, std::array<double, 2> to) {
      for (double v : to_pincer(yaw, {to[0] - from[0], to[1] - from[1]})) put(scale * v);
    };
    const std::array<double, 2> block = {s.obj_pos_m[0], s.obj_pos_m[1]};
    put_seen(grasp, block);
    put(std::sin(s.obj_rot_rad[2] - yaw));
    put(std::cos(s.obj_rot_rad[2] - yaw));
    put_seen({s.hand_pos_m[0], s.hand_pos_m[1]}, handle);
    put_seen(block, interior_closed_xy_);
  }

  TaskState state(const observation_t& obs, const SceneBodies& bodies) const override {
    check_joint_count(obs);
    TaskState s;
    s.obj_pos_m = to_arena(obs.object_pos);
    s.obj_rot_rad = quat_to_euler_xyz(obs.object_quat);
    s.hand_pos_m = to_arena(obs.ee_pos);
    s.wrist_rot_x_rad = quat_to_euler_xyz(obs.ee_quat)[2];
    s.hand_q_rad = {obs.q.back(), obs.q[0], obs.q[1], obs.q[2]};  // opening first, then the arm
    s.joint_qd_rad_s.assign(obs.qd.begin(), obs.qd.end());
    // Without the drawer's pose the state is incomplete: never learned from (like a stale object).
    s.drawer_open_m = bodies.drawer_valid
                          ? axis_[0] * (interior_closed_xy_[0] - bodies.drawer_pos_m[0]) +
                                axis_[1] * (interior_closed_xy_[1] - bodies.drawer_pos_m[1])
                          : 0.0;
    s.object_valid = obs.object_valid && bodies.drawer_valid;
    return s;
  }

  double reward(int task, const TaskState& s) const override {
    return task_reward(task, s) - edge_weight_ * arm_edges(s);
  }

  bool success(int task, const TaskState& s) const override {
    if (!s.object_valid) return false;
    switch (task) {
      case kGrasp:
        return hand_to_block(s) < grasp_radius_m_ && !s.hand_q_rad.empty() &&
               s.hand_q_rad[0] < grasp_opening_max_rad_;
      case kFillDrawer:
        return block_to_interior_closed(s) < fill_radius_m_ &&
               s.drawer_open_m < closed_tolerance_m_;
      case kPullOpen: return s.drawer_open_m > open_success_m_;
      default: break;
    }
    throw FamilyError("family 'pincer_arm': no task " + std::to_string(task));
  }

  int select(const TaskState& s) const override {
    const int prev = s.prev_task.empty() ? -1 : task_index(s.prev_task);
    switch (prev) {
      // A block pushed into the drawer is fill_drawer's to finish (close the drawer on it): the
      // grasp cannot take it from the closed drawer, and run R4 tried for 20k steps.
      case kGrasp: return success(kGrasp, s) || block_in_drawer(s) ? kFillDrawer : kGrasp;
      case kFillDrawer:
        if (success(kFillDrawer, s)) return kPullOpen;
        return success(kGrasp, s) || block_in_drawer(s) ? kFillDrawer : kGrasp;
      case kPullOpen: return success(kPullOpen, s) ? kGrasp : kPullOpen;
      default: break;
    }
    // First phase: start where the state is in the cycle.
    if (block_in_drawer(s) && s.drawer_open_m <= open_success_m_) return kPullOpen;
    return success(kGrasp, s) ? kFillDrawer : kGrasp;
  }

  const ActionBox& action_box(int task) const override {
    if (task < 0 || task >= num_tasks()) {
      throw FamilyError("family 'pincer_arm': no task " + std::to_string(task));
    }
    return boxes_[static_cast<std::size_t>(task)];
  }

  action_t action(int task, const observation_t& obs, std::span<const float> a,
                  int /*phase_step*/) const override {
    check_joint_count(obs);
    const ActionBox& box = action_box(task);
    if (a.size() != static_cast<std::size_t>(kActDim)) {
      throw FamilyError("family 'pincer_arm': action needs 4 values, got " +
                        std::to_string(a.size()));
    }
    double u[kActDim];
    scale_to_box(box, a, u);
    const bool arm = (box.enable_mask & (1 << kArmBit)) != 0;
    const bool pincer = (box.enable_mask & (1 << kPincerBit)) != 0;
    action_t out{};
    // Every joint is commanded directly (config/robots/pincer_arm.yaml: all of kind hand), in the
    // robot's order: shoulder, elbow, wrist, then the opening. An arm joint's target is its
    // measured angle plus at most max_joint_step_rad, kept inside action.<joint>_range_rad (inside
    // the robot's soft ranges: a joint pushed beyond it by a contact is taken back in).
    out.n_hand = kJoints;
    out.hand_q_target.resize(kJoints);
    for (int j = 0; j < 3; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double step_rad = arm ? max_joint_step_rad_[k] * u[j + 1] : 0.0;
      out.hand_q_target[k] =
          std::clamp(obs.q[k] + step_rad, arm_range_rad_[k][0], arm_range_rad_[k][1]);
    }
    out.hand_q_target[3] = pincer ? opening_target(obs.q.back(), u[0]) : obs.q.back();
    // No joint follows the end-effector target (the robot has no joint of kind arm): it is the
    // measured pose, which keeps the controller's workspace clamp quiet.
    std::copy(std::begin(obs.ee_pos), std::end(obs.ee_pos), out.ee_pos_target);
    std::copy(std::begin(obs.ee_quat), std::end(obs.ee_quat), out.ee_quat_target);
    out.enable_mask = box.enable_mask;
    return out;
  }

 private:
  // The task's own reward (the file's header), without the arm's edge cost.
  double task_reward(int task, const TaskState& s) const {
    const double opening = s.hand_q_rad.empty() ? 0.0 : s.hand_q_rad[0];
    switch (task) {
      case kGrasp: {
        const double d = hand_to_block(s);
        double r = -grasp_w_reach_ * d - grasp_w_align_ * std::abs(block_across_axis(s));
        // Closing below approach_opening_rad pays near the block (d <= close_near_m: in full,
        // close_weight) and costs farther from it (d >= 3 close_near_m: in full,
        // far_close_weight), linearly between. A policy hovering 1 mm outside a sharp edge was
        // never paid for closing (training: 15k steps at 1.6 cm with the edge at 1.5 cm).
        const double closed_by = std::max(0.0, grasp_approach_opening_rad_ - opening);
        const double near = std::clamp(2.0 - d / grasp_close_near_m_, -1.0, 1.0);
        r += (near > 0.0 ? grasp_w_close_ : grasp_w_far_close_) * near * closed_by;
        return success(kGrasp, s) ? r + grasp_bonus_ : r;
      }
      case kFillDrawer: {
        const double r =
            -fill_w_block_ * block_route_m(s) - fill_w_drawer_ * std::max(0.0, s.drawer_open_m);
        return success(kFillDrawer, s) ? r + fill_bonus_ : r;
      }
      case kPullOpen: {
        const auto handle = handle_xy(s);
        const double r =
            -pull_w_reach_ * std::hypot(s.hand_pos_m[0] - handle[0], s.hand_pos_m[1] - handle[1]) +
            pull_w_open_ * s.drawer_open_m;
        return success(kPullOpen, s) ? r + pull_bonus_ : r;
      }
      default: break;
    }
    throw FamilyError("family 'pincer_arm': no task " + std::to_string(task));
  }

  // Sum over the arm joints of how deep each is in the band of edge_band_rad at the edge of its
  // range: 0 inside, 1 at the edge (or beyond). 0 for a state without the arm's joints (a CSV row).
  double arm_edges(const TaskState& s) const {
    if (s.hand_q_rad.size() != 4 || edge_band_rad_ <= 0) return 0.0;
    double sum = 0;
    for (std::size_t j = 0; j < 3; ++j) {
      const double q = s.hand_q_rad[j + 1];
      const double inside = std::min(q - arm_range_rad_[j][0], arm_range_rad_[j][1] - q);
      sum += std::clamp(1.0 - inside / edge_band_rad_, 0.0, 1.0);
    }
    return sum;
  }
  void check_joint_count(const observation_t& obs) const {
    if (obs.n_joints != kJoints || obs.q.size() != static_cast<std::size_t>(kJoints)) {
      throw FamilyError("family 'pincer_arm': observation has " + std::to_string(obs.n_joints) +
                        " joints, the robot " + robot_file_ +
                        " has 4 (shoulder, elbow, wrist, pincer): wrong robot for this family?");
    }
  }
  // The opening target: u = -1 closed .. +1 open across action.opening_range_rad, at most
  // max_opening_step_rad from the measured opening (pincer.yaml says why of both).
  double opening_target(double measured_rad, double u) const {
    const double lo = opening_range_rad_[0], hi = opening_range_rad_[1];
    const double wanted_rad = lo + std::min(1.0, (u + 1.0) / (open_from_action_ + 1.0)) * (hi - lo);
    return std::clamp(wanted_rad, measured_rad - max_opening_step_rad_,
                      measured_rad + max_opening_step_rad_);
  }
  std::array<double, 3> to_arena(const double (&p)[3]) const {
    return {p[0] - center_m_[0], p[1] - center_m_[1], p[2] - table_z_m_};
  }
  // A point given in the drawer frame (u along axis_, v to its left, metres) about `origin`.
  std::array<double, 2> drawer_to_world(std::array<double, 2> origin,
                                        std::array<double, 2> uv) const {
    return {origin[0] + axis_[0] * uv[0] - axis_[1] * uv[1],
            origin[1] + axis_[1] * uv[0] + axis_[0] * uv[1]};
  }
  // The drawer slides along -axis_ as it opens.
  std::array<double, 2> handle_xy(const TaskState& s) const {
    return {handle_closed_xy_[0] - axis_[0] * s.drawer_open_m,
            handle_closed_xy_[1] - axis_[1] * s.drawer_open_m};
  }
  // The grasp point: pincer site + grasp_offset_m along the pincer's axis, xy.
  std::array<double, 2> grasp_xy(const TaskState& s) const {
    return {s.hand_pos_m[0] + grasp_offset_m_ * std::cos(s.wrist_rot_x_rad),
            s.hand_pos_m[1] + grasp_offset_m_ * std::sin(s.wrist_rot_x_rad)};
  }
  // A world xy vector in the pincer's frame: (ahead along its axis, to its left); and back.
  static std::array<double, 2> to_pincer(double yaw_rad, std::array<double, 2> v) {
    return from_pincer(-yaw_rad, v);
  }
  static std::array<double, 2> from_pincer(double yaw_rad, std::array<double, 2> v) {
    const double c = std::cos(yaw_rad), sn = std::sin(yaw_rad);
    return {c * v[0] - sn * v[1], sn * v[0] + c * v[1]};
  }
  // Grasp point to the block centre, xy.
  double hand_to_block(const TaskState& s) const {
    const auto g = grasp_xy(s);
    return std::hypot(g[0] - s.obj_pos_m[0], g[1] - s.obj_pos_m[1]);
  }
  // The block centre's offset across the pincer's axis (m, + to the pincer's left).
  double block_across_axis(const TaskState& s) const {
    return to_pincer(s.wrist_rot_x_rad,
                     {s.obj_pos_m[0] - s.hand_pos_m[0], s.obj_pos_m[1] - s.hand_pos_m[1]})[1];
  }
  // How far the block still has to go into the closed drawer, by a way the drawer's walls leave
  // open. In the drawer frame where the drawer is now (u toward its back, v to its left, origin
  // the interior's centre), the lane is the strip |v| <= lane_half_width_m from the mouth point
  // M (u = -interior half depth - mouth_margin_m, v = 0) on: from inside it, straight to the
  // closed interior's centre; from beside the drawer, back along -u to M's line, then to M and in;
  // from in front of it, to M and in. (No block fits behind the drawer: the scene's filler.)
  double block_route_m(const TaskState& s) const {
    const double mouth_u = -interior_half_uv_[0] - fill_mouth_margin_m_;
    const auto [u, v] = block_in_drawer_frame(s);
    // Inside the interior (the drawer open or not) or in the lane, the way in is straight. The
    // interior is wider than the lane: a block inside it by a side wall was paid, until run Y1,
    // as if it had to go out through the mouth and in again (15k steps of fill phases there).
    if (block_in_drawer(s) || (std::abs(v) <= fill_lane_half_width_m_ && u >= mouth_u)) {
      return block_to_interior_closed(s);
    }
    const double back_to_mouth_line = std::max(0.0, u - mouth_u);
    const double to_mouth = std::hypot(std::min(u, mouth_u) - mouth_u, v);
    const double mouth_to_closed = std::max(0.0, s.drawer_open_m) - mouth_u;
    return back_to_mouth_line + to_mouth + mouth_to_closed;
  }
  double block_to_interior_closed(const TaskState& s) const {
    return std::hypot(s.obj_pos_m[0] - interior_closed_xy_[0],
                      s.obj_pos_m[1] - interior_closed_xy_[1]);
  }
  // The block inside the drawer's interior where the drawer is now.
  bool block_in_drawer(const TaskState& s) const {
    const auto [u, v] = block_in_drawer_frame(s);
    return std::abs(u) < interior_half_uv_[0] && std::abs(v) < interior_half_uv_[1];
  }
  // The block centre (u, v) in the drawer frame where the drawer is now (origin the interior's
  // centre, u along axis_, v to its left).
  std::array<double, 2> block_in_drawer_frame(const TaskState& s) const {
    const double dx = s.obj_pos_m[0] - (interior_closed_xy_[0] - axis_[0] * s.drawer_open_m);
    const double dy = s.obj_pos_m[1] - (interior_closed_xy_[1] - axis_[1] * s.drawer_open_m);
    return {axis_[0] * dx + axis_[1] * dy, -axis_[1] * dx + axis_[0] * dy};
  }

  std::string robot_file_, scene_file_, constants_json_;
  std::array<double, 2> center_m_{};
  double table_z_m_ = 0;
  double max_opening_step_rad_ = 0, open_from_action_ = 1.0, offset_scale_per_m_ = 1.0;
  std::array<double, 2> opening_range_rad_{};
  std::array<double, 3> max_joint_step_rad_{};
  std::array<std::array<double, 2>, 3> arm_range_rad_{};  // shoulder, elbow, wrist
  double edge_band_rad_ = 0, edge_weight_ = 0;
  std::array<double, 2> interior_closed_xy_{}, handle_closed_xy_{}, axis_{1, 0};
  std::array<double, 2> interior_half_uv_{};
  double grasp_w_reach_ = 0, grasp_w_align_ = 0, grasp_w_close_ = 0, grasp_w_far_close_ = 0;
  double grasp_close_near_m_ = 0;
  double grasp_approach_opening_rad_ = 0;
  double grasp_offset_m_ = 0, grasp_radius_m_ = 0;
  double grasp_opening_max_rad_ = 0, grasp_bonus_ = 0;
  double fill_w_block_ = 0, fill_w_drawer_ = 0, fill_radius_m_ = 0, closed_tolerance_m_ = 0;
  double fill_mouth_margin_m_ = 0, fill_lane_half_width_m_ = 0;
  double fill_bonus_ = 0;
  double pull_w_reach_ = 0, pull_w_open_ = 0, open_success_m_ = 0, pull_bonus_ = 0;
  std::vector<ActionBox> boxes_;
};

}  // namespace

std::unique_ptr<TaskFamily> make_pincer_arm_family(const std::string& yaml_path) {
  FamilyConfig config(yaml_path);
  return std::make_unique<PincerArmFamily>(config);
}

}  // namespace mtrf::host
