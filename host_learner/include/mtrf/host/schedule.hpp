#pragma once
// Which policy runs each phase, per training method (issue 7; the MTRF paper's algorithm 1 and
// its baselines). A run learns a fixed set of policies ("slots"), each with its own SAC agent and
// replay buffer; a phase is T policy steps of one slot.
//
//   mtrf              one slot per task of the family; after each phase the family's task-graph
//                     selection function picks the next task from the state reached.
//   sac               one slot, the family's forward task, run continuously (no resets).
//   reset_controller  Leave No Trace: a forward slot and a reset slot that learns to bring the
//                     system back to the forward task's start states (rewarded with the task
//                     that leads into the forward task); phases alternate, and a forward phase
//                     aborts early when the reset agent's Q falls below a threshold.
//   perturbation      R3L: a forward slot and a perturbation slot rewarded by novelty (RND);
//                     phases alternate.
#include <string>
#include <vector>

#include "mtrf/host/task_family.hpp"

namespace mtrf::host {

enum class Method { Mtrf, Sac, ResetController, Perturbation };

Method parse_method(const std::string& name);  // throws std::invalid_argument listing the names
const char* to_string(Method m);

// One learned policy. It acts through `action_task`'s action box and mapping and learns from
// `reward_task`'s reward, or from RND novelty when `novelty` is set. Its phases are scored with
// `reward_task`'s success predicate (never successful when novelty is set).
struct PolicySlot {
  std::string name;  // file names in the run folder and task_name[] in training_stats_t
  int reward_task = 0;
  int action_task = 0;
  bool novelty = false;
};

class Schedule {
 public:
  // `sac_task` (>= 0, Method::Sac only): the one task the baseline trains instead of the
  // family's forward task.
  Schedule(Method method, const TaskFamily& family, int sac_task = -1);

  Method method() const { return method_; }
  const std::vector<PolicySlot>& slots() const { return slots_; }
  int slot_index(const std::string& name) const;  // -1 if none

  // The slot to run after `finished` (-1: the first phase) given the state reached. For mtrf the
  // transition is checked against the family's declared edges (FamilyError if undeclared).
  int next(int finished, TaskState s) const;

  // Slot of the forward policy and, for reset_controller, of the reset policy (-1: none).
  int forward_slot() const { return 0; }
  int reset_slot() const { return method_ == Method::ResetController ? 1 : -1; }

 private:
  Method method_;
  const TaskFamily* family_;
  std::vector<PolicySlot> slots_;
};

}  // namespace mtrf::host
