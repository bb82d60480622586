#pragma once
// The controller's comms side (docs/design.md §5, §6): LCM in and out, IK. Never in the RT thread.
//
// In:  <robot>/ACTION and <robot>/COMMAND through the gates (inbound.hpp); <robot>/MOCAP.
//      ACTION's queue holds 1 message (latest value wins); COMMAND's holds 16, because a dropped
//      estop or reset is worse than a late one. Both are drained without blocking.
// Out: <robot>/OBS at the policy rate, <robot>/STATE and <robot>/CTRL_STATUS at the status rate,
//      <robot>/SAFETY_EVENT for every event, when they happen.
// An accepted action becomes a TargetSet: hand joints from hand_q_target, arm joints from
// damped-least-squares IK of the end-effector target (clamped to the workspace box), per-group
// follow flags from enable_mask.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "mtrf/msg/auth.hpp"
#include "mtrf/msg/messages.hpp"
#include "mtrf/robot_description/description.hpp"
#include "mtrf/rt_controller/controller.hpp"
#include "mtrf/rt_controller/cycle_stats.hpp"
#include "mtrf/rt_controller/inbound.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"
#include "mtrf/safety/limits.hpp"

namespace mtrf::rt {

struct CommsConfig {
  std::string lcm_url;  // "" : LCM's default (LCM_DEFAULT_URL)
  // When set, this LCM instead of one opened on lcm_url (the in-process robot's in-memory LCM,
  // sim_robot/); it must outlive the Comms, and only the Comms' thread may handle it.
  lcm::LCM* lcm = nullptr;
  msg::AuthKey key = msg::AuthKey::disabled();
  int mocap_body = 0;  // mocap_t.body_id of the task object
};

class Comms {
 public:
  // Throws std::runtime_error when LCM cannot be opened on the URL.
  Comms(const robot::Description& d, ControllerChannels& channels, Kinematics& kinematics,
        CommsConfig config);
  ~Comms();  // unsubscribes from a CommsConfig::lcm, which may live on
  Comms(const Comms&) = delete;
  Comms& operator=(const Comms&) = delete;

  // Handles every inbound message already received (does not block). `now_ns`: the controller's
  // monotonic clock (virtual in lockstep), used for ages.
  void drain_inbound(int64_t now_ns);
  // Blocks up to timeout_ms for inbound traffic, then drains. Returns false on an LCM error.
  bool wait_inbound(int timeout_ms, int64_t now_ns);

  // Takes the RT thread's newest state, samples and events; publishes SAFETY_EVENT at once.
  void collect();
  void publish_status(int64_t now_ns);  // STATE + CTRL_STATUS
  void publish_observation(int64_t now_ns);
  // Lockstep: publishes OBS for the next step, then waits up to timeout_ms for the action that
  // answers it (obs_step == that step). True when it arrived.
  bool exchange_observation(int64_t now_ns, int timeout_ms);
  // Lockstep IDLE: publishes the observation, then waits up to timeout_ms (wall clock) for a
  // command, accepted or refused. Returns false on timeout.
  bool wait_for_command(int64_t now_ns, int timeout_ms);

  const StateSnapshot& state() const { return state_; }
  int64_t observation_step() const { return step_; }
  const RefusalCounts& action_refusals() const { return action_gate_.refusals(); }
  const RefusalCounts& command_refusals() const { return command_gate_.refusals(); }
  int64_t actions_accepted() const { return actions_accepted_; }

 private:
  void on_action(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_mocap(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void publish_event(const safety::Event& e, int64_t utime);
  std::string attention() const;
  std::string reset_blocked() const;
  FaultRecord fault_record_;  // the newest FAULT's cycle record, written to stderr
  template <class Msg>
  void publish(const std::string& channel, Msg& m);

  const robot::Description* d_;
  ControllerChannels* channels_;
  Kinematics* kinematics_;
  CommsConfig config_;
  msg::Layout layout_;
  std::unique_ptr<lcm::LCM> owned_lcm_;  // unless CommsConfig::lcm
  lcm::LCM* lcm_;
  std::vector<lcm::Subscription*> subscriptions_;
  ActionGate action_gate_;
  CommandGate command_gate_;
  safety::WorkspaceBox workspace_;
  std::vector<int> hand_joints_;
  std::vector<int> arm_joints_;

  StateSnapshot state_;
  bool have_state_ = false;
  CycleStats stats_;
  int64_t now_ns_ = 0;
  int64_t step_ = 0;  // next observation step
  int64_t actions_accepted_ = 0;
  int64_t commands_accepted_ = 0;  // wakes wait_for_command()
  int64_t answered_step_ = -1;  // obs_step of the newest accepted action
  int64_t rejected_mocap_ = 0;
  std::string last_reject_reason_;
  mocap_t mocap_{};
  int64_t mocap_arrival_ns_ = -1;
  bool workspace_clamped_ = false;
  // Bus load: worst-case wire time of one cycle's frames per bus (hw budget), and the frame
  // counters at the previous status, to turn measured frame rates into a load fraction.
  std::vector<double> wire_us_per_cycle_;
  std::vector<double> frames_per_cycle_;
  std::vector<uint64_t> last_frames_;
  int64_t last_status_ns_ = -1;

  // Reused messages (sized once).
  action_t action_;
  command_t command_;
  observation_t obs_;
  joint_state_t joint_state_;
  controller_status_t status_;
  safety_event_t event_;
  int64_t seq_obs_ = 0, seq_state_ = 0, seq_status_ = 0, seq_event_ = 0;
};

}  // namespace mtrf::rt
