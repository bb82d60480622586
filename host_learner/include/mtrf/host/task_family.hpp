#pragma once
// A task family (docs/design.md §1, §9; the MTRF paper's appendices A and D): K tasks learned
// together without resets, each with its own SAC agent and replay buffer. The family defines, per
// task: reward, success predicate, action box and enable mask; and for the family: observation
// features, the mapping of a policy output to an action_t, the task graph's declared edges and
// its selection function. Constants come from a YAML file (host_learner/config/families/).
//
// Reset-free learning needs every task reachable from every other through declared edges:
// TaskGraph::validate() refuses a family with a dead end, naming it. At run time a selection
// outside the declared edges is an error (TaskGraph::check_transition).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mtrf/host/task_state.hpp"
#include "mtrf/msg/messages.hpp"

namespace mtrf::host {

// A family's configuration or graph is unusable; what() names the file/key/value or the task.
class FamilyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where a task's actions may go: per action dimension a sub-box of [-1, 1] (the policy output is
// scaled onto it, scale_to_box) and the action groups that follow (bit g <=> robot description
// action group g; cleared groups hold, e.g. fingers frozen during insertion).
struct ActionBox {
  std::vector<double> lo, hi;  // act_dim() each, -1 <= lo <= hi <= 1
  int32_t enable_mask = 0;
};

// One coordinate of a policy output onto its box [lo, hi]: `a` clamped to [-1, 1] (a non-finite
// value counts as 0), then u = lo + (a + 1) / 2 (hi - lo), so a = -1 gives lo, 1 gives hi and 0
// the midpoint. Scaled, not clipped: clipping a box narrower than [-1, 1] made the rest of the
// policy's range a plateau where the actor gets no gradient. [-1, 1] is the identity (exactly);
// lo == hi is that constant.
inline double scale_to_box(double lo, double hi, float a) {
  const double v = std::isfinite(a) ? std::clamp(static_cast<double>(a), -1.0, 1.0) : 0.0;
  return lo + (v + 1.0) / 2.0 * (hi - lo);
}
// Every coordinate: u[i] = scale_to_box(box.lo[i], box.hi[i], a[i]) (a, u of the box's size).
void scale_to_box(const ActionBox& box, std::span<const float> a, std::span<double> u);

class TaskGraph {
 public:
  TaskGraph(std::vector<std::string> tasks, std::vector<std::pair<int, int>> edges);
  // Throws FamilyError unless every task reaches every other through declared edges, naming a
  // dead end ("task 'lift' cannot reach 'recenter' through declared edges ...").
  void validate(const std::string& family) const;
  bool has_edge(int from, int to) const;
  // Throws FamilyError if from -> to is not a declared edge (from < 0: the first phase, any task).
  void check_transition(int from, int to) const;
  const std::vector<std::string>& tasks() const { return tasks_; }
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }
  std::string dot(const std::string& family) const;  // Graphviz digraph

 private:
  std::vector<std::string> tasks_;
  std::vector<std::pair<int, int>> edges_;
};

// Extra tracked bodies of the scene beyond the task object (mocap_t.body_id >= 1): the pincer's
// drawer is body 1. Positions in the world frame.
inline constexpr int32_t kDrawerBodyId = 1;  // mocap_t.body_id of the pincer's drawer
struct SceneBodies {
  bool drawer_valid = false;
  std::array<double, 3> drawer_pos_m{};
};

class TaskFamily {
 public:
  virtual ~TaskFamily() = default;

  const std::string& name() const { return name_; }
  const TaskGraph& graph() const { return graph_; }
  int num_tasks() const { return static_cast<int>(graph_.tasks().size()); }
  const std::string& task_name(int task) const;
  int task_index(std::string_view name) const;  // throws FamilyError naming the known tasks

  // Robot description and sim scene the family runs on (paths relative to the source tree).
  virtual std::string robot_file() const = 0;
  virtual std::string scene_file() const = 0;
  // The CSV columns the family reads (graph --describe), in TaskState's CSV names.
  virtual std::vector<std::string> columns() const = 0;
  // One JSON object with every constant used (goals, thresholds, weights, boxes).
  virtual std::string constants_json() const = 0;

  // Observation features of the policies (one vector for every task of the family).
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  virtual void features(const TaskState& s, std::span<float> out) const = 0;
  // The robot's observation in the family's arena frame.
  virtual TaskState state(const observation_t& obs, const SceneBodies& bodies) const = 0;

  virtual double reward(int task, const TaskState& s) const = 0;
  virtual bool success(int task, const TaskState& s) const = 0;
  // True for the perturbation task: its reward is novelty (RND), computed by the trainer.
  virtual bool is_perturbation(int task) const = 0;
  // The forward task (the family's goal task, the `sac` baseline's only task) and, for the
  // reset_controller baseline, the task whose start states the reset agent returns to.
  virtual int forward_task() const = 0;

  // The graph's selection function: the task to practise next given the state reached.
  // `s.prev_task` names the task just run ("" at the first phase). Must return a declared
  // successor of prev_task (the trainer checks through graph().check_transition).
  virtual int select(const TaskState& s) const = 0;

  virtual const ActionBox& action_box(int task) const = 0;
  // The action_t for policy output `a` (act_dim values, scaled onto the task's box,
  // scale_to_box) of `task` at step `phase_step` of its phase (scripted parts, such as the arm
  // during pickup, use it).
  virtual action_t action(int task, const observation_t& obs, std::span<const float> a,
                          int phase_step) const = 0;

  // Data sharing (TrainOptions::share_data): the policy output of `to_task` that commands what
  // `a` commanded as `from_task`'s output, into `out` (act_dim values each). False when `to_task`
  // cannot command it: the transition is then not stored for `to_task`, whose critic would
  // otherwise learn a consequence its own action does not have. The default maps each coordinate
  // through the two boxes (scale_to_box and its inverse) and needs equal enable masks; a
  // coordinate `to_task` holds constant (lo == hi) must have commanded that constant, one it
  // scales must lie inside its box. Equal boxes give `a` back unchanged. A family whose action()
  // depends on the task beyond its box and mask (a scripted arm) overrides it.
  virtual bool relabel_action(int from_task, std::span<const float> a, int to_task,
                              std::span<float> out) const;

 protected:
  TaskFamily(std::string name, TaskGraph graph)
      : name_(std::move(name)), graph_(std::move(graph)) {}

 private:
  std::string name_;
  TaskGraph graph_;
};

// The families by name: valve, pipe, lightbulb, basketball, pincer. `config_dir` holds
// <family>.yaml; the YAML is validated (FamilyError names file, key and value) and the graph too.
// Hand joints are the last n_hand joints of the robot (16 for dhand_sawyer, 1 for the pincer);
// action() checks the observation's joint count against the family's robot.
std::unique_ptr<TaskFamily> make_family(const std::string& name, const std::string& config_dir);
std::vector<std::string> family_names();

}  // namespace mtrf::host
