#pragma once
// The RT core of rt_controller: one call of step_rt() is one control cycle (docs/design.md §4, §6):
//
//   read replies -> check measured state (hard limits, reply and motor watchdogs) -> apply
//   commands -> take the newest joint targets -> soft limits -> trajectory limiter -> joint PD
//   + gravity feed-forward -> torque and torque-rate clamps -> write commands -> hand state,
//   events and cycle samples to the comms thread.
//
// Before any valid target arrives (and in every mode but RUNNING) the controller holds: INIT
// homes to the description's home pose from the measured positions, IDLE holds its targets,
// HOLD brakes to a stop within the limiter's limits, SAFE_IDLE holds with low gains, FAULT
// stops by its causes' kind (safety::StopKind: brakes and holds like HOLD, re-enabling motors
// that latched COMMAND_TIMEOUT into that hold, or damps only when a measurement or a drive is
// not trusted), RECOVERING (reset_fault with only the EE outside the box) moves the EE slowly
// back into the box and to its home point with gravity feed-forward and every check but the
// workspace box armed, then goes IDLE.
//
// Start-up (docs/can_protocol.md §8): zero commands until every joint replied, ENABLE (repeated
// every kEnableRepeatCycles), then normal cycles only once every joint acknowledged ENABLE *and*
// sent a reply without fault bits after that acknowledgement (bounded: FAULT naming the joint if
// not within startup_enable_timeout_cycles). Meanwhile a joint whose motor already applies
// commands is held where it was then (or damped while a FAULT damps), and every measurement
// check (hard range, velocity, temperature, encoder plausibility, bus-off) is armed from the
// cycle every joint has answered. reset_fault goes through the same ENABLE step. step_rt()
// allocates nothing, takes no lock, logs nothing and does no I/O other than the bus
// (tests/rt_controller counts allocations over 10 000 cycles).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mtrf/hw/codec.hpp"
#include "mtrf/rt_controller/cycle_record.hpp"
#include "mtrf/rt_controller/cycle_stats.hpp"
#include "mtrf/rt_controller/gravity.hpp"
#include "mtrf/rt_controller/joint_bus.hpp"
#include "mtrf/rt_controller/limiter.hpp"
#include "mtrf/rt_controller/spsc.hpp"
#include "mtrf/safety/limits.hpp"
#include "mtrf/safety/mode_machine.hpp"
#include "mtrf/safety/watchdogs.hpp"

namespace mtrf::rt {

inline constexpr int kMaxJoints = 64;  // capacity of the fixed-size exchange structs

// Start-up: ENABLE is broadcast again every this many cycles until every joint is enabled
// (a lost acknowledgement, or a latch that came back, costs 10 ms, not 100).
inline constexpr int kEnableRepeatCycles = 10;

// Reply fault bits that mean the motor is not applying our commands (docs/can_protocol.md §7),
// and those of them that say nothing is wrong with the drive (it timed out on a command gap, or
// is off): a FAULT's hold clears them by itself.
inline constexpr uint8_t kBadMotorBits =
    hw::protocol::fault::kLatchedMask | hw::protocol::fault::kDisabled;
inline constexpr uint8_t kRecoverableMotorBits =
    hw::protocol::fault::kCommandTimeout | hw::protocol::fault::kDisabled;
// A motor whose reply bits need a person (a driver, encoder, supply or temperature fault).
constexpr bool motor_needs_person(uint8_t bits) {
  return (bits & kBadMotorBits & ~kRecoverableMotorBits) != 0;
}

template <class T>
using JointArray = std::array<T, kMaxJoints>;

// Per-joint settings the RT core needs (SI units), filled from the robot description.
struct JointConfig {
  safety::JointLimits limits;
  double acceleration_rad_s2 = 0;
  double jerk_rad_s3 = 0;
  double kp_Nm_per_rad = 0;
  double kd_Nm_s_per_rad = 0;
  double home_rad = 0;
  bool arm = false;  // gets gravity feed-forward
};

struct ControllerConfig {
  double period_s = 0.001;
  std::vector<JointConfig> joints;
  double action_hold_s = 0.2;
  double action_safe_idle_s = 2.0;
  int reply_missing_cycles = 5;
  int overrun_consecutive_max = 20;
  int overrun_single_max_periods = 5;
  safety::LimitRules limit_rules;
  // SAFE_IDLE: kp, kd scaled down (docs/design.md §6: low gains).
  double safe_idle_gain_scale = 0.2;
  double homed_tolerance_rad = 0.01;    // INIT -> IDLE once every joint is this close to home
  double homed_tolerance_rad_s = 0.05;  // ... and this slow
  int startup_listen_cycles = 5;        // cycles of zero commands before ENABLE (protocol §8)
  // Longest wait for every joint's first reply, then FAULT (reply_timeout naming the first
  // joint that never answered) instead of waiting forever.
  int startup_listen_timeout_cycles = 5000;
  // After ENABLE: longest wait for every joint's acknowledgement and a clean reply after it,
  // then FAULT (motor_fault with the reply's bits, or reply_timeout when nothing came).
  int startup_enable_timeout_cycles = 1000;
  // INIT's move home (after start-up) must arrive within this, else FAULT homing_timeout naming
  // the joint farthest from home (contact, or a joint held by something, blocks it).
  double homing_timeout_s = 30.0;
  // RECOVERING (docs/safety.md "Workspace recovery"): reset_fault of a workspace-only FAULT is
  // accepted when every joint is this slow; the move runs at this fraction of each joint's
  // velocity, acceleration and jerk limits and must end (setpoint at its target, EE inside the
  // box grown by workspace_fault_margin_m, every joint this slow again) within the timeout, else
  // FAULT (workspace) again.
  double recovery_start_velocity_max_rad_s = 0.2;
  double recovery_limit_scale = 0.25;
  double recovery_timeout_s = 30.0;
  // The move (docs/safety.md "Workspace recovery"): the EE straight back into the box, then
  // straight to where it is at the home pose, and it stays there. Every
  // recovery_retarget_cycles the arm's target becomes the measured q plus the damped least
  // squares step (damping recovery_dls_damping_m) that moves the EE by at most recovery_step_m
  // toward the aim: the nearest point recovery_inset_m inside every face until the EE is inside
  // the box shrunk by half the inset, then the home pose's EE position, until it is within
  // recovery_arrive_m of it. Not recovery_progress_m nearer the aim within recovery_stall_s
  // (a contact, a joint on its soft limit): on the way into the box, the move home in joint
  // space instead; inside it, the arm stays where it is.
  double recovery_inset_m = 0.05;
  double recovery_step_m = 0.02;
  int recovery_retarget_cycles = 100;
  double recovery_dls_damping_m = 0.05;
  double recovery_arrive_m = 0.02;
  double recovery_progress_m = 0.005;
  double recovery_stall_s = 3.0;
  // End-effector box (world frame): a measured EE outside it, grown by the margin, faults.
  bool has_workspace = false;
  std::array<double, 3> workspace_min_m{}, workspace_max_m{};
  double workspace_fault_margin_m = 0.05;
};

// Comms -> RT: joint targets from one accepted action (after IK), newest wins.
struct TargetSet {
  int64_t session_id = 0;
  int64_t action_seq = -1;
  int64_t received_ns = 0;            // controller monotonic clock at acceptance
  JointArray<double> q_target_rad{};  // description order
  JointArray<uint8_t> follow{};       // 1: the joint follows this action; 0: keeps its target
};

// Comms -> RT: a validated command.
struct CommandRequest {
  safety::Verb verb = safety::Verb::Hold;
  int64_t session_id = 0;
};

inline constexpr int kMaxBuses = 8;

struct BusSnapshot {
  uint8_t state = 0;  // hw::BusState
  uint64_t tx_frames = 0, rx_frames = 0;
  uint64_t errors = 0;  // error frames + queue full + decode errors + TX refusals
};

// In FAULT: what a reset_fault sent now would be refused for (docs/safety.md "Leaving FAULT").
enum class ResetBlock : uint8_t {
  None,              // it would be accepted (or the controller is not in FAULT)
  NotHeard,          // start-up has not heard from every joint yet
  CausePresent,      // a fault was raised this cycle (its code and joint)
  OutsideLimits,     // a joint outside its hard position, velocity or temperature limit
  NoReply,           // a joint's reply is missing this cycle
  MovingOutsideBox,  // the EE outside the box and a joint faster than the recovery start
};

// RT -> comms: the controller's state after a cycle.
struct StateSnapshot {
  int64_t cycle = 0;
  int64_t now_ns = 0;
  safety::Mode mode = safety::Mode::Init;
  int64_t session_id = 0;
  uint64_t fault_bits = 0;
  int64_t action_seq_applied = -1;
  int64_t action_age_ns = -1;
  int worst_reply_joint = -1;
  int worst_reply_missing_cycles = 0;
  bool shutdown_requested = false;
  bool held_by_command = false;  // an operator's HOLD is latched (safety::ModeMachine)
  bool motors_enabled = false;   // start-up is over: every motor enabled and replying clean
  int64_t commands_refused = 0;
  int64_t last_command_result = 0;  // safety::CommandResult of the newest command
  ResetBlock reset_block = ResetBlock::None;
  int reset_block_joint = -1;                                    // the joint it names, -1: none
  safety::FaultCode reset_block_code = safety::FaultCode::None;  // CausePresent: the cause
  JointArray<double> q_rad{}, qd_rad_s{}, tau_Nm{}, temperature_C{};
  JointArray<double> q_setpoint_rad{}, tau_command_Nm{};
  JointArray<uint8_t> motor_faults{};
  int n_buses = 0;
  std::array<BusSnapshot, kMaxBuses> buses{};
};

struct ControllerChannels {
  Mailbox<TargetSet> targets;         // comms -> RT
  Ring<CommandRequest, 16> commands;  // comms -> RT
  Mailbox<StateSnapshot> state;       // RT -> comms
  Ring<safety::Event, 256> events;    // RT -> comms
  Ring<CycleSample, 4096> samples;    // RT loop -> comms
  // RT -> comms: the cycles before each FAULT (cycle_record.hpp).
  Mailbox<FaultRecord> fault_record;
};

class Controller {
 public:
  // Throws std::invalid_argument naming the joint or field when the config is unusable.
  Controller(ControllerConfig config, JointBus& bus, GravityModel& gravity,
             ControllerChannels& channels);

  // One control cycle. now_ns: monotonic time of this cycle (virtual in lockstep);
  // lateness_ns: how late the previous cycle finished relative to its deadline (0 in lockstep).
  // The loop that calls it pushes the cycle's timing to channels.samples.
  void step_rt(int64_t now_ns, int64_t lateness_ns) noexcept;

  // A controlled stop before the process ends (SIGTERM, shutdown; docs/safety.md "Stopping the
  // controller"): RUNNING goes to HOLD, and every mode that moves the joints brakes them to the
  // limiter's stopping point and holds there; stopped_rt() says when the robot is at rest, so
  // that the loop may disable the motors.
  void begin_stop_rt() noexcept;
  bool stopped_rt() const noexcept;

  safety::Mode mode() const { return modes_.mode(); }
  const StateSnapshot& last_state() const { return state_; }

 private:
  // Listening: zero commands until every joint replied; Enabling: ENABLE sent, waiting for the
  // acks and a clean reply after them; Failed: that wait timed out (FAULT), limp until
  // reset_fault; Running: normal cycles.
  enum class Startup : uint8_t { Listening, Enabling, Failed, Running };

  void read_and_check_rt(int64_t now_ns, int64_t lateness_ns);
  bool step_startup_rt();  // true while start-up goes on (no normal checks this cycle)
  void record_cycle_rt(int64_t lateness_ns, uint64_t tx_frames, uint64_t rx_frames);
  void begin_enabling_rt();
  void update_model_rt();
  struct ResetVerdict {
    safety::ResetCheck check = safety::ResetCheck::Outside;
    ResetBlock block = ResetBlock::None;
    int joint = -1;
  };
  ResetVerdict reset_check_rt() const;
  void start_recovery_rt();
  void aim_into_box_rt();
  void step_recovery_rt(LimiterResult r);
  void set_limiter_scale_rt(double scale);
  void apply_commands_rt(int64_t now_ns);
  void apply_targets_rt(int64_t now_ns);
  void choose_limiter_target_rt();
  void brake_to_stop_rt(safety::Mode mode);
  void compute_torques_rt();
  void reseed_from_measured_rt();
  void follow_measured_rt(std::size_t j);
  void fault_rt(const safety::Event& e);
  void hold_in_fault_rt();
  void damp_in_fault_rt(const safety::Event& e);
  bool damped_rt(std::size_t j) const;
  void clear_motor_latches_rt();
  void flush_events_rt();

  ControllerConfig config_;
  std::size_t n_;
  JointBus* bus_;
  GravityModel* gravity_;
  ControllerChannels* channels_;

  safety::ModeMachine modes_;
  safety::SoftLimits soft_;
  safety::HardLimitMonitor hard_;
  safety::TorqueLimiter torque_;
  safety::ActionWatchdog action_watchdog_;
  safety::ReplyWatchdog reply_watchdog_;
  safety::DeadlineMonitor deadline_;
  safety::EventList events_;
  std::unique_ptr<safety::WorkspaceBox> workspace_;

  Limiter<Dynamic> limiter_;
  Limiter<Dynamic>::Input lim_in_;
  Limiter<Dynamic>::Output lim_out_;

  Startup startup_ = Startup::Listening;
  int startup_cycles_ = 0;
  int64_t listen_cycles_ = 0;  // cycles spent listening for the first replies
  safety::Mode last_mode_ = safety::Mode::Init;

  std::vector<hw::JointReply> replies_;
  std::vector<hw::JointCommand> commands_;
  std::unique_ptr<bool[]> replied_;
  std::unique_ptr<bool[]> ever_replied_;
  std::unique_ptr<bool[]> enable_acked_;
  std::unique_ptr<bool[]> acked_before_read_;  // enable_acked_ as it was before this cycle's read
  std::unique_ptr<bool[]> clean_after_ack_;    // newest reply after the ack had no fault bit
  std::vector<double> startup_hold_rad_;       // where an enabled joint is held during start-up
  CycleRecorder recorder_;
  FaultRecord fault_record_;  // the copy handed to comms at a FAULT's start
  bool fault_recorded_ = false;
  uint64_t tx_total_ = 0, rx_total_ = 0;  // frames over every bus, as of the previous cycle
  std::vector<double> q_, qd_, tau_measured_, temperature_;
  std::vector<double> hold_target_;    // the target in every mode but RUNNING
  std::vector<double> action_target_;  // the newest accepted action's targets (soft-clamped)
  std::vector<double> tau_g_, tau_;
  std::vector<uint8_t> motor_faults_;
  std::vector<safety::Event> limit_faults_;  // this cycle's hard-limit violations, one per joint
  double ee_m_[3] = {0, 0, 0};               // measured EE (world), valid when ee_valid_
  bool ee_valid_ = false;
  int64_t recovery_cycles_ = 0;  // cycles of RECOVERING with the motors enabled
  // RECOVERING's stage; recovery_target_: the arm's targets of the Cartesian stages.
  enum class RecoveryStage { IntoBox, ToHomePoint, Settle, Home };
  void enter_recovery_stage_rt(RecoveryStage stage);
  RecoveryStage recovery_stage_ = RecoveryStage::Home;
  double recovery_best_m_ = 0.0;     // the EE's nearest to its aim in this stage ...
  int64_t recovery_best_cycle_ = 0;  // ... first reached at this recovery cycle
  double home_ee_m_[3] = {0, 0, 0};  // the EE at the home pose (world), when home_ee_valid_
  bool home_ee_valid_ = false;
  std::vector<double> recovery_target_;
  std::vector<double> jacobian_;  // the EE's position Jacobian, 3 x n_, row-major
  int64_t homing_cycles_ = 0;     // cycles of INIT's move home with the motors enabled
  bool has_arm_joints_ = false;   // RECOVERING homes the arm; without one, every joint
  bool stopping_ = false;         // begin_stop_rt() was called
  bool stop_braking_ = false;     // ... and hold_target_ is its stopping point
  // FAULT: the joints a latched cause damps (StopKind::Damp: their measurement or drive is not
  // trusted) until the reset; every other joint holds. fault_damping_: at least one is.
  std::unique_ptr<bool[]> damped_;
  bool fault_damping_ = false;
  uint8_t fault_motor_bits_ = 0;  // the motor bits of this FAULT's motor_fault events, or-ed
  int64_t fault_cycles_ = 0;      // cycles in FAULT (the latch-clearing cadence)
  // A fault other than a motor's (latched in the drive) raised this cycle: a present cause.
  safety::FaultCode present_cause_ = safety::FaultCode::None;
  int present_cause_joint_ = -1;
  TargetSet incoming_;
  CommandRequest request_;
  StateSnapshot state_;
  int64_t action_seq_applied_ = -1;
  int64_t commands_refused_ = 0;
  int64_t last_command_result_ = 0;
  int64_t cycle_ = 0;
};

}  // namespace mtrf::rt
