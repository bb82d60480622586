#pragma once
// The learning host's view of one robot over LCM (docs/design.md §5): it starts a session, reads
// each observation_t, answers it with an action_t for that step, and watches controller_status_t.
// It never assumes the robot is healthy: a step that comes back in HOLD is resumed, a FAULT or a
// silent controller ends the run with a reason. Signs what it sends when given a key.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "mtrf/host/task_family.hpp"
#include "mtrf/msg/auth.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/messages.hpp"

namespace mtrf::robot {
struct Description;
}  // namespace mtrf::robot

namespace mtrf::host {

// The robot cannot go on: faulted, gone silent, or its session ended. what() says which.
class RobotError : public std::runtime_error {
 public:
  enum class Kind {
    Fault,         // the controller is in FAULT: an operator must look (never retried)
    Silent,        // no status or observation within the timeout (controller gone or restarting)
    SessionEnded,  // the controller ended our session (SAFE_IDLE after a long silence of ours)
    Setup,         // LCM could not be opened
    Auth,          // the controller refuses our tags: a wrong key, or a key on one side only
  };
  RobotError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }
  // Silent and SessionEnded clear when the controller is back in IDLE: a new session continues.
  bool recoverable() const { return kind_ == Kind::Silent || kind_ == Kind::SessionEnded; }

 private:
  Kind kind_;
};

// What the link did to this host's session traffic, as the host can tell (docs/training.md
// "Lost and duplicated datagrams"). Counted over the RobotEnv's life, across sessions.
struct LinkCounts {
  int64_t observations_missed = 0;     // steps of our session never seen (a gap in OBS steps)
  int64_t observation_duplicates = 0;  // OBS for a step already received (ignored)
  int64_t actions_not_applied = 0;     // the next OBS shows our answer to the previous one was
                                       // not applied (lost, or later than the controller waited)
};

// A robot that lives in this process (sim_robot::InProcessRobot, made by the host_learner
// program) and is reached through the RobotEnv's own LCM, opened in memory: to the RobotEnv it
// is a robot over LCM like any other. The RobotEnv owns it and stops it before its LCM closes.
class LocalRobot {
 public:
  virtual ~LocalRobot() = default;
};
// What a local robot simulates: the robot description and the MuJoCo scene (paths to open),
// and the seed of the simulation (sim_bridge --seed).
struct LocalRobotSpec {
  std::string robot_path, scene_path;
  std::uint64_t seed = 1;
};
using LocalRobotFactory = std::function<std::unique_ptr<LocalRobot>(
    lcm::LCM& env_lcm, const std::string& robot_id, const LocalRobotSpec& spec)>;

struct RobotEnvConfig {
  std::string robot_id = "dhand0";
  std::string lcm_url;  // "": LCM_DEFAULT_URL or LCM's default; ignored with local_robot
  msg::AuthKey key = msg::AuthKey::disabled();
  std::chrono::milliseconds timeout{10'000};  // longest wait for a status or an observation
  LocalRobotFactory local_robot;              // set: the robot is in this process (LCM "memq://")
  LocalRobotSpec local_spec;                  // what local_robot simulates
  // Set (SIGTERM): ends the waits that have no time limit (an operator's hold), as SessionEnded.
  const std::atomic<bool>* stop_requested = nullptr;
};

class RobotEnv {
 public:
  RobotEnv(msg::Layout layout, RobotEnvConfig config);

  // Waits for the controller to be ready (IDLE or SAFE_IDLE), starts `session_id`, waits for
  // RUNNING. Throws RobotError Auth when, half a second after the first start_session, the
  // controller is not RUNNING and its CTRL_STATUS counts at least as many refusals for a bad
  // tag since then as we sent start_session (a key mismatch, said within a second).
  void start_session(int64_t session_id);
  // The next observation after the last one returned (blocks up to the timeout). Through an
  // operator's HOLD (held_by_command) it waits, without a time limit, for their resume; the
  // host's own lateness (a HOLD not commanded) it resumes at once.
  const observation_t& next_observation();
  // Answers `obs` with `action` (fields other than stamps and session are the caller's).
  void send_action(const observation_t& obs, action_t action);

  // Tracked scene bodies beyond the task object (mocap body ids >= 1; the pincer's drawer),
  // newest sample each, read straight from MOCAP (the controller forwards only body 0).
  const SceneBodies& bodies() const { return bodies_; }
  // Newest <robot>/SIM_STATE (sim_bridge's whole MuJoCo state as the set_state command that
  // restores it) and how many arrived; never set on a real robot.
  const std::optional<sim_command_t>& sim_state() const { return sim_state_; }
  int64_t sim_states_received() const { return sim_states_received_; }
  // The observation next_observation() returned last (valid once one was returned).
  bool has_observation() const { return last_step_ >= 0; }
  const observation_t& last_observation() const { return current_; }
  // The newest observation received, of any session (the controller publishes in FAULT too).
  const std::optional<observation_t>& newest_observation() const { return latest_; }

  // Evaluation's restores (sim_restore.hpp): a COMMAND verb for the current session, a
  // SIM_COMMAND (stamped here), and handling LCM until pred() holds (RobotError naming
  // `waiting_for` after the timeout).
  void send_command(int8_t verb) { command(verb); }
  void send_sim_command(sim_command_t c);
  void wait_until(const std::function<bool()>& pred, const char* waiting_for);

  const std::optional<controller_status_t>& status() const { return status_; }
  // The motor bits (docs/can_protocol.md §7) of every motor_fault event since the last
  // clear_fault_record(), or-ed: what the fault policy judges a motor_fault by.
  uint8_t motor_fault_bits() const { return motor_fault_bits_; }
  void clear_fault_record() { motor_fault_bits_ = 0; }
  int64_t session_id() const { return session_; }
  int64_t resumes() const { return resumes_; }
  const LinkCounts& link() const { return link_; }
  lcm::LCM& lcm() { return lcm_; }
  const msg::Layout& layout() const { return layout_; }

 private:
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_observation(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_mocap(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_sim_state(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_safety_event(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  std::string fault_text(int64_t fault_bits) const;
  void command(int8_t verb);
  template <class Msg>
  void publish(std::string_view name, const Msg& m);
  template <class Pred>
  void spin_until(Pred pred, const char* waiting_for);
  [[noreturn]] void throw_faulted(int64_t fault_bits) const;
  void throw_if_stop_requested() const;
  void announce_operator_hold();
  void wait_while_held_by_operator();

  msg::Layout layout_;
  RobotEnvConfig config_;
  lcm::LCM lcm_;
  std::optional<controller_status_t> status_;
  std::optional<observation_t> latest_;
  SceneBodies bodies_;
  std::optional<sim_command_t> sim_state_;
  int64_t sim_states_received_ = 0;
  std::string fault_cause_;  // detail of the newest safety event that faulted the controller
  uint8_t motor_fault_bits_ = 0;
  int64_t sim_seq_ = 0;
  observation_t current_;
  int64_t last_step_ = -1;
  int64_t session_ = 0;
  int64_t command_seq_ = 0;
  int64_t action_seq_ = 0;
  int64_t resumes_ = 0;
  bool operator_hold_announced_ = false;  // "held by an operator" said once per hold
  LinkCounts link_;
  int64_t bad_tags_ = 0;  // ACTION and COMMAND the controller refused for a bad tag (its count)
  int64_t answered_step_ = -1;  // the observation step our newest action answered (this session)
  int64_t answer_seq_ = -1;     // that action's seq
  std::unique_ptr<LocalRobot> local_;  // after lcm_: stopped before it closes
};

// One line on the measured state a reset_fault is judged on (rt_controller refuses it while a
// joint is outside its hard range and, with the end effector outside the workspace, while a
// joint still moves): the joints of `o` outside their hard range and the fastest joint against
// its velocity limit. For the message of a run stopped in FAULT.
std::string describe_measured_state(const robot::Description& d, const observation_t& o);

}  // namespace mtrf::host
