// The RT core end to end on the loopback bus with the virtual motor firmware and a simple plant
// (loopback_rig.hpp). Each test states a behaviour of docs/design.md §6 / docs/safety.md and checks
// its deadline in control cycles (1 ms).

#include "mtrf/rt_controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "loopback_rig.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"

namespace mtrf::rt {
namespace {

using safety::FaultCode;
using safety::Mode;
using safety::Verb;
using testing::LoopbackRig;

bool has_event(const std::vector<safety::Event>& events, FaultCode code) {
  return std::any_of(events.begin(), events.end(), [&](const auto& e) { return e.code == code; });
}

TEST(Controller, StartsLimpEnablesHomesAndReachesIdle) {
  LoopbackRig rig;
  rig.q[0] = 0.3;  // start away from home
  rig.q[8] = 0.5;
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Init);
  EXPECT_FALSE(rig.firmware->enabled(0)) << "the controller listens before enabling";
  const double t = rig.run_until([&] { return rig.mode() == Mode::Idle; }, 30.0);
  ASSERT_GT(t, 0.0) << "never homed";
  EXPECT_TRUE(rig.firmware->enabled(0));
  const auto home = rig.home();
  for (std::size_t j = 0; j < rig.n; ++j) {
    EXPECT_NEAR(rig.q[j], home[j], rig.config.homed_tolerance_rad)
        << rig.description.joints[j].name;
  }
}

TEST(Controller, RefusesASessionUntilHomed) {
  LoopbackRig rig;
  rig.cycle();
  rig.command(Verb::StartSession, 1);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Init);
  EXPECT_GT(rig.state().commands_refused, 0);
}

// Runs the rig until the firmware has processed ENABLE on every joint (the acks are on the bus);
// returns the cycles it took, -1 if not within `max_cycles`.
int cycles_until_all_enabled(LoopbackRig& rig, int max_cycles) {
  for (int i = 1; i <= max_cycles; ++i) {
    rig.cycle();
    bool all = true;
    for (std::size_t j = 0; j < rig.n; ++j) all = all && rig.firmware->enabled(static_cast<int>(j));
    if (all) return i;
  }
  return -1;
}

bool any_torque_commanded(const StateSnapshot& s, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j)
    if (s.tau_command_Nm[j] != 0.0) return true;
  return false;
}

// Fault: a motor acknowledges ENABLE, and its replies after the ack still carry a latched
// COMMAND_TIMEOUT (the race seen after a controller restart: the ack alone is not the motor's
// state). Expected: the controller stays in start-up instead of going on and faulting; that
// joint gets no torque while its replies carry the latch, the others are held meanwhile; the
// ENABLE repeated every kEnableRepeatCycles clears the latch, and start-up ends only on a clean
// reply from every joint, then homes to IDLE with no fault. Deadline: start-up over within 3
// ENABLE repeats (30 cycles) of the latch.
TEST(ControllerStartup, WaitsForACleanReplyAfterTheEnableAckNotForTheAckAlone) {
  LoopbackRig rig;
  rig.q[0] = 0.2;  // away from home
  const int enabled_at = cycles_until_all_enabled(rig, 100);
  ASSERT_GT(enabled_at, 0);
  constexpr int kJoint = 5;
  rig.firmware->inject_fault_bits(kJoint, hw::protocol::fault::kCommandTimeout);
  int left_startup = -1;
  for (int i = 1; i <= 300 && left_startup < 0; ++i) {
    rig.cycle();
    const StateSnapshot& s = rig.state();
    if ((s.motor_faults[kJoint] & hw::protocol::fault::kLatchedMask) != 0) {
      ASSERT_EQ(s.tau_command_Nm[kJoint], 0.0) << "a torque to a motor reporting its latch";
      ASSERT_FALSE(s.motors_enabled) << "start-up over while a joint reported its latch";
    }
    if (s.motors_enabled) {
      left_startup = i;
      // Leaving start-up, the controller has seen this joint's motor applying commands again.
      EXPECT_EQ(s.motor_faults[kJoint] & hw::protocol::fault::kLatchedMask, 0);
    }
  }
  ASSERT_GT(left_startup, 0) << "never left start-up";
  EXPECT_LE(left_startup, 3 * kEnableRepeatCycles);
  const auto events = rig.events();
  EXPECT_FALSE(has_event(events, FaultCode::MotorFault));
  EXPECT_NE(rig.mode(), Mode::Fault);
  ASSERT_TRUE(rig.bring_up());
  EXPECT_EQ(rig.state().fault_bits, 0U);
}

// Fault: the motors of one bus never answer at start-up (unpowered, or unplugged). Expected:
// INIT does not wait forever: FAULT reply_timeout naming the first of those joints when
// startup_listen_timeout_cycles (5000 cycles = 5 s) have passed, with zero commands all along;
// reset_fault is refused while they stay silent; once they answer, reset_fault goes through
// ENABLE and homing to IDLE.
TEST(ControllerStartup, FaultsNamingAMotorThatNeverAnswers) {
  LoopbackRig rig;
  rig.silent_bus = 1;
  int kJoint = static_cast<int>(rig.n);
  for (const auto& g : rig.layout.buses[1].groups)
    for (uint16_t j : g.joints) kJoint = std::min(kJoint, static_cast<int>(j));
  int faulted_at = -1;
  for (int i = 1; i <= 6000 && faulted_at < 0; ++i) {
    rig.cycle();
    ASSERT_FALSE(any_torque_commanded(rig.state(), rig.n))
        << "a command before every joint answered";
    if (rig.mode() == Mode::Fault) faulted_at = i;
  }
  ASSERT_GT(faulted_at, 0) << "INIT waited forever";
  EXPECT_EQ(faulted_at, rig.config.startup_listen_timeout_cycles);
  const auto events = rig.events();
  const auto e = std::find_if(events.begin(), events.end(),
                              [](const auto& x) { return x.code == FaultCode::ReplyTimeout; });
  ASSERT_NE(e, events.end());
  EXPECT_EQ(e->joint, kJoint);
  rig.command(Verb::ResetFault, 0);
  rig.run_for(0.1);
  EXPECT_EQ(rig.mode(), Mode::Fault) << "reset while the motor is still silent";
  rig.silent_bus = -1;
  rig.run_for(0.01);
  rig.command(Verb::ResetFault, 0);
  EXPECT_GT(rig.run_until([&] { return rig.mode() == Mode::Idle; }, 30.0), 0.0);
}

// Fault: something holds a joint away from home during INIT's move home (an external torque
// well above what the joint's PD applies near home). Expected: INIT does not wait forever: FAULT
// homing_timeout naming that joint (measured: its distance from home) once homing_timeout_s
// (2 s here) of homing with the motors enabled have passed, a hold; once freed, reset_fault
// goes to IDLE.
TEST(ControllerStartup, HomingBlockedByAJointHeldAwayFaultsNamingIt) {
  LoopbackRig rig;
  rig.config.homing_timeout_s = 2.0;
  rig.controller =
      std::make_unique<Controller>(rig.config, *rig.joint_bus, rig.gravity, rig.channels);
  constexpr std::size_t kJoint = 8;
  rig.q[kJoint] = rig.home()[kJoint] - 0.3;
  rig.external_Nm.assign(rig.n, 0.0);
  // Pushes the joint away from home harder than the PD pulls it back within 0.1 rad of it.
  rig.external_Nm[kJoint] = -0.1 * rig.description.joints[kJoint].gains.kp_Nm_per_rad;
  const double t = rig.run_until([&] { return rig.mode() != Mode::Init; }, 5.0);
  ASSERT_GT(t, 0.0) << "INIT waited forever";
  ASSERT_EQ(rig.mode(), Mode::Fault);
  EXPECT_GT(t, 2.0);
  EXPECT_LT(t, 2.5);
  const auto events = rig.events();
  const auto e = std::find_if(events.begin(), events.end(),
                              [](const auto& x) { return x.code == FaultCode::HomingTimeout; });
  ASSERT_NE(e, events.end());
  EXPECT_EQ(e->joint, static_cast<int>(kJoint));
  EXPECT_GT(e->measured, rig.config.homed_tolerance_rad);
  rig.external_Nm[kJoint] = 0.0;
  rig.run_for(0.5);
  rig.command(Verb::ResetFault, 0);
  EXPECT_GT(rig.run_until([&] { return rig.mode() == Mode::Idle; }, 1.0), 0.0);
}

// The rig's motors re-made (a power cycle of every drive), joint `hot` with an over-temperature
// limit below ambient: its ENABLE fails (FAULT_PERSISTS) and its replies carry the fault.
void remake_firmware(LoopbackRig& rig, int hot) {
  sim::FirmwareConfig fw;
  for (std::size_t j = 0; j < rig.n; ++j) {
    const auto& l = rig.description.joints[j].limits;
    fw.motors.push_back(sim::MotorModel::for_joint(l.torque_Nm, l.temperature_max_C));
  }
  if (hot >= 0) fw.motors[static_cast<std::size_t>(hot)].temperature_limit_C = 0.0;
  std::vector<hw::Bus*> sim_ends;
  for (std::size_t k = 1; k < rig.owned.size(); k += 2) sim_ends.push_back(rig.owned[k].get());
  rig.firmware = std::make_unique<sim::VirtualFirmware>(rig.layout, sim_ends, fw);
}

// Fault: a motor whose fault persists (over-temperature cause present) never enables: its ENABLE
// is refused and every reply carries fault bits. Expected: FAULT motor_fault naming that joint
// (measured = its reply's fault bits) when the bounded wait startup_enable_timeout_cycles
// (1000 cycles = 1 s) after ENABLE is over, never a normal cycle before; once the drive is
// healthy (power-cycled), reset_fault goes through ENABLE again and reaches IDLE.
TEST(ControllerStartup, FaultsNamingTheJointWhenItsRepliesNeverComeCleanAfterEnable) {
  LoopbackRig rig;
  constexpr int kJoint = 9;
  remake_firmware(rig, kJoint);
  int enabled_at = -1;  // every joint but kJoint enabled: ENABLE went out
  int faulted_at = -1;
  for (int i = 1; i <= 1200 && faulted_at < 0; ++i) {
    rig.cycle();
    if (enabled_at < 0 && rig.firmware->enabled(0)) enabled_at = i;
    ASSERT_FALSE(rig.state().motors_enabled) << "a normal cycle at " << i;
    ASSERT_EQ(rig.state().tau_command_Nm[kJoint], 0.0) << "a torque to the joint never enabled";
    if (rig.mode() == Mode::Fault) faulted_at = i;
  }
  ASSERT_GT(enabled_at, 0);
  ASSERT_GT(faulted_at, 0);
  EXPECT_FALSE(rig.firmware->enabled(kJoint));
  EXPECT_NEAR(faulted_at - enabled_at, rig.config.startup_enable_timeout_cycles, 2);
  const auto events = rig.events();
  const auto e = std::find_if(events.begin(), events.end(),
                              [](const auto& x) { return x.code == FaultCode::MotorFault; });
  ASSERT_NE(e, events.end());
  EXPECT_EQ(e->joint, kJoint);
  EXPECT_NE(static_cast<int>(e->measured) & hw::protocol::fault::kDisabled, 0);
  remake_firmware(rig, -1);
  rig.run_for(0.05);
  rig.command(Verb::ResetFault, 0);
  ASSERT_GT(rig.run_until([&] { return rig.mode() == Mode::Idle; }, 1.0), 0.0);
  rig.run_for(0.1);
  EXPECT_EQ(rig.mode(), Mode::Idle);
  EXPECT_EQ(rig.state().fault_bits, 0U);
  EXPECT_TRUE(rig.firmware->enabled(kJoint));
}

class RunningController : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(rig.bring_up());
    rig.command(Verb::StartSession, 1);
    rig.cycle();
    ASSERT_EQ(rig.mode(), Mode::Running);
    rig.events();
  }
  // Sends `target` at the policy rate (every 100 cycles) for `seconds`.
  void follow(const std::vector<double>& target, double seconds) {
    const auto cycles = static_cast<int>(seconds * 1000);
    for (int i = 0; i < cycles; ++i) {
      if (i % 100 == 0) rig.target(target, 1, seq++);
      rig.cycle();
    }
  }
  LoopbackRig rig;
  int64_t seq = 0;
};

TEST_F(RunningController, FollowsTheSessionsTargetsWithinLimits) {
  std::vector<double> target = rig.home();
  for (std::size_t j = 7; j < rig.n; ++j) target[j] += 0.2;  // every hand joint
  target[3] -= 0.3;                                          // one arm joint
  double max_v_ratio = 0;
  const auto cycles = 4000;
  for (int i = 0; i < cycles; ++i) {
    if (i % 100 == 0) rig.target(target, 1, seq++);
    rig.cycle();
    for (std::size_t j = 0; j < rig.n; ++j) {
      max_v_ratio =
          std::max(max_v_ratio, std::abs(rig.qd[j]) / rig.config.joints[j].limits.velocity_rad_s);
      ASSERT_LE(std::abs(rig.state().tau_command_Nm[j]), rig.config.joints[j].limits.torque_Nm);
    }
  }
  EXPECT_EQ(rig.mode(), Mode::Running);
  for (std::size_t j = 0; j < rig.n; ++j) EXPECT_NEAR(rig.q[j], target[j], 0.01) << j;
  EXPECT_LT(max_v_ratio, 1.5) << "measured velocity stays near the limiter's limit";
  EXPECT_EQ(rig.state().action_seq_applied, seq - 1);
}

// Fault: every frame lost both ways (a cable pulled) while RUNNING. Expected: FAULT
// reply_timeout after reply_missing_cycles (5) cycles, and the controller hands the comms thread
// the record of the cycles before it (cycle_record.hpp): the last 5 show no joint's reply and
// no frame in, while the commands still went out every cycle; the log text names the joints.
TEST_F(RunningController, AFaultHandsOverTheRecordOfTheCyclesBeforeIt) {
  rig.run_for(0.3);
  rig.frames_lost = true;
  ASSERT_GT(rig.run_until([&] { return rig.mode() == Mode::Fault; }, 0.1), 0.0);
  FaultRecord r;
  ASSERT_TRUE(rig.channels.fault_record.read(r));
  EXPECT_EQ(r.count, kRecordCycles);
  EXPECT_NE(r.fault_bits & safety::fault_bit(FaultCode::ReplyTimeout), 0U);
  const CycleRecord& last = r.cycles[kRecordCycles - 1];
  EXPECT_EQ(last.cycle, r.fault_cycle);
  int silent = 0;
  for (int k = kRecordCycles - 1; k >= 0 && r.cycles[static_cast<std::size_t>(k)].replied_mask == 0;
       --k)
    ++silent;
  EXPECT_EQ(silent, rig.config.reply_missing_cycles);
  for (int k = kRecordCycles - silent; k < kRecordCycles; ++k) {
    EXPECT_EQ(r.cycles[static_cast<std::size_t>(k)].rx_frames, 0U);
    EXPECT_GT(r.cycles[static_cast<std::size_t>(k)].tx_frames, 0U) << "commands still sent";
  }
  const CycleRecord& before = r.cycles[static_cast<std::size_t>(kRecordCycles - silent - 1)];
  EXPECT_EQ(before.replied_mask, (uint64_t{1} << rig.n) - 1) << "every joint replied before";
  const std::string text = format_fault_record(r, rig.description);
  EXPECT_NE(text.find("5 with a joint's reply missing"), std::string::npos) << text;
  EXPECT_NE(text.find("no reply from " + rig.description.joints[0].name), std::string::npos)
      << text;
  EXPECT_FALSE(rig.channels.fault_record.read(r)) << "one record per FAULT";
}

TEST_F(RunningController, FrozenJointsKeepTheirTargets) {
  std::vector<double> target = rig.home();
  for (std::size_t j = 0; j < rig.n; ++j) target[j] += 0.1;
  std::vector<uint8_t> follow(rig.n, 1);
  for (std::size_t j = 0; j < 7; ++j) follow[j] = 0;  // arm scripted: not from this action
  for (int i = 0; i < 3000; ++i) {
    if (i % 100 == 0) rig.target(target, 1, seq++, &follow);
    rig.cycle();
  }
  const auto home = rig.home();
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(rig.q[j], home[j], 0.01) << j;
  for (std::size_t j = 7; j < rig.n; ++j) EXPECT_NEAR(rig.q[j], target[j], 0.01) << j;
}

TEST_F(RunningController, ClampsTargetsToTheSoftRangeAndSaysSo) {
  std::vector<double> target = rig.home();
  const auto& lim = rig.config.joints[9].limits;
  target[9] = lim.position_max_rad + 1.0;
  follow(target, 2.0);
  EXPECT_NEAR(rig.q[9], lim.position_max_rad - lim.soft_margin_rad, 0.01);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::PositionSoftLimit));
  EXPECT_EQ(rig.mode(), Mode::Running);
}

TEST_F(RunningController, IgnoresATargetSetContainingNaN) {
  std::vector<double> target = rig.home();
  target[12] = std::numeric_limits<double>::quiet_NaN();
  target[13] += 0.3;
  follow(target, 1.0);
  const auto home = rig.home();
  EXPECT_NEAR(rig.q[13], home[13], 0.01) << "no part of an untrusted set is used";
}

TEST_F(RunningController, HoldsAt200msWithoutActionsAndStopsWithinLimits) {
  std::vector<double> target = rig.home();
  target[10] += 1.0;
  rig.target(target, 1, seq++);
  const int64_t last_action_ns = rig.now_ns;
  rig.run_for(0.05);  // moving
  ASSERT_GT(std::abs(rig.state().q_setpoint_rad[10] - rig.home()[10]), 1e-3);
  const double t = rig.run_until([&] { return rig.mode() == Mode::Hold; }, 1.0);
  ASSERT_GT(t, 0.0);
  const double hold_after_s = static_cast<double>(rig.now_ns - last_action_ns) * 1e-9;
  EXPECT_NEAR(hold_after_s, 0.200, 0.0015) << "HOLD on the first cycle at 200 ms";
  EXPECT_TRUE(has_event(rig.events(), FaultCode::ActionTimeout));
  // Decelerates to a stop: the setpoint keeps moving forward (no swing back), its speed never
  // exceeds the limit, and it reaches zero.
  const double v_max = rig.config.joints[10].limits.velocity_rad_s;
  double previous = rig.state().q_setpoint_rad[10];
  double speed = 0;
  for (int i = 0; i < 1500; ++i) {
    rig.cycle();
    const double step = rig.state().q_setpoint_rad[10] - previous;
    ASSERT_GE(step, -1e-12) << "swung back at cycle " << i;  // the motion was positive
    speed = std::abs(step) / rig.config.period_s;
    previous = rig.state().q_setpoint_rad[10];
    ASSERT_LE(speed, v_max * (1 + 1e-9));
  }
  EXPECT_LT(speed, 1e-6) << "stopped";
  EXPECT_EQ(rig.mode(), Mode::Hold);
}

TEST_F(RunningController, SafeIdlesAt2sAndEndsTheSession) {
  rig.target(rig.home(), 1, seq++);
  const int64_t last_action_ns = rig.now_ns;
  ASSERT_GT(rig.run_until([&] { return rig.mode() == Mode::SafeIdle; }, 3.0), 0.0);
  EXPECT_NEAR(static_cast<double>(rig.now_ns - last_action_ns) * 1e-9, 2.0, 0.0015);
  EXPECT_EQ(rig.state().session_id, 0);
  rig.command(Verb::StartSession, 1);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::SafeIdle) << "an old session id cannot come back";
  rig.command(Verb::StartSession, 2);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Running);
}

TEST_F(RunningController, ResumeAfterHoldFollowsAgain) {
  rig.run_until([&] { return rig.mode() == Mode::Hold; }, 1.0);
  ASSERT_EQ(rig.mode(), Mode::Hold);
  rig.command(Verb::Resume, 1);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Running);
}

TEST_F(RunningController, FaultsOnTheFifthCycleWithoutMotorReplies) {
  rig.replying = false;  // every motor goes silent
  int cycles = 0;
  while (rig.mode() != Mode::Fault && cycles < 50) {
    rig.cycle();
    ++cycles;
  }
  // The first cycle still reads the replies sent before the silence; the 5th cycle without a
  // reply (the 6th step) faults.
  EXPECT_EQ(cycles, 6);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::ReplyTimeout));
}

TEST_F(RunningController, FaultsWhenAMotorReportsADriverFault) {
  rig.firmware->inject_fault_bits(15, hw::protocol::fault::kDriverFault);
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Fault);
  const auto events = rig.events();
  ASSERT_TRUE(has_event(events, FaultCode::MotorFault));
  EXPECT_EQ(std::find_if(events.begin(), events.end(),
                         [](const auto& e) { return e.code == FaultCode::MotorFault; })
                ->joint,
            15);
}

TEST_F(RunningController, FaultsInTheCycleAJointPassesItsHardLimit) {
  const auto& lim = rig.config.joints[2].limits;
  rig.q[2] = lim.position_max_rad + 0.01;  // e.g. pushed by a collision
  rig.cycle();                             // the plant reports it
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Fault);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::PositionHardLimit));
}

TEST_F(RunningController, FaultsOnAnEncoderSpike) {
  rig.firmware->set_encoder_offset(20, 0.3);
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Fault);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::EncoderSpike));
}

TEST_F(RunningController, FaultsAfterTwentyConsecutiveOverruns) {
  for (int i = 0; i < 19; ++i) rig.cycle(100'000);
  EXPECT_EQ(rig.mode(), Mode::Running);
  rig.cycle(100'000);
  EXPECT_EQ(rig.mode(), Mode::Fault);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::DeadlineMiss));
}

// Fault: e-stop while joint 0 moves toward a target 0.5 rad away. Expected (docs/safety.md
// "Stop categories"): FAULT at once and a controlled stop: the joint brakes within the limiter's
// limits (the torque never changes faster than the torque-rate limit) to a standstill within
// 1 s (the arm joint's jerk-limited stopping profile), and then holds that position (drift
// below 1 mrad over 1 s).
TEST_F(RunningController, EstopFaultsAtOnceAndBrakesToAHold) {
  std::vector<double> target = rig.home();
  target[0] += 0.5;
  rig.target(target, 1, seq++);
  rig.run_for(0.1);
  ASSERT_GT(std::abs(rig.qd[0]), 0.1) << "joint 0 should be moving";
  rig.command(Verb::Estop, 0);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Fault);
  const double step_Nm = rig.config.joints[0].limits.torque_rate_Nm_s * rig.config.period_s;
  double previous = rig.state().tau_command_Nm[0];
  for (int i = 0; i < 1000; ++i) {
    rig.cycle();
    const double tau = rig.state().tau_command_Nm[0];
    ASSERT_LE(std::abs(tau - previous), step_Nm + 1e-9);
    previous = tau;
  }
  EXPECT_LT(std::abs(rig.qd[0]), 0.01) << "stopped within 1 s";
  EXPECT_LT(rig.q[0], target[0]) << "stopped short of the target, not driven on to it";
  const double stopped_at = rig.q[0];
  rig.run_for(1.0);
  EXPECT_NEAR(rig.q[0], stopped_at, 1e-3) << "held";
  EXPECT_EQ(rig.mode(), Mode::Fault);
}

// Fault: an encoder offset on joint 20 (a measurement that cannot be trusted). Expected: FAULT;
// that joint is damped only (-kd qd, reached at the torque-rate limit within 0.3 s, its setpoint
// following the measurement), never held on that measurement; every other joint holds: over
// the next second its setpoint stands still and it stays within 5 mrad of it.
TEST_F(RunningController, AnEncoderSpikeDampsItsJointAndTheOthersHold) {
  constexpr std::size_t kSpiked = 20;
  rig.firmware->set_encoder_offset(static_cast<int>(kSpiked), 0.3);
  rig.cycle();
  rig.cycle();
  ASSERT_EQ(rig.mode(), Mode::Fault);
  rig.run_for(0.3);
  const auto s = rig.state();
  const double damping = -rig.config.joints[kSpiked].kd_Nm_s_per_rad * s.qd_rad_s[kSpiked];
  EXPECT_NEAR(s.tau_command_Nm[kSpiked], damping, 1e-6);
  EXPECT_NEAR(s.q_setpoint_rad[kSpiked], s.q_rad[kSpiked], 1e-12)
      << "the setpoint follows the measurement";
  double worst_setpoint_move = 0, worst_error = 0;
  for (int i = 0; i < 1000; ++i) {
    rig.cycle();
    const auto now = rig.state();
    for (std::size_t j = 0; j < rig.n; ++j) {
      if (j == kSpiked) continue;
      worst_setpoint_move =
          std::max(worst_setpoint_move, std::abs(now.q_setpoint_rad[j] - s.q_setpoint_rad[j]));
      worst_error = std::max(worst_error, std::abs(now.q_rad[j] - now.q_setpoint_rad[j]));
    }
  }
  EXPECT_EQ(rig.mode(), Mode::Fault);
  EXPECT_LE(worst_setpoint_move, 1e-9) << "the others hold where they stopped";
  EXPECT_LE(worst_error, 0.005);
}

// The controlled stop before the process ends (SIGTERM, shutdown; docs/safety.md "Stopping the
// controller"), while joint 0 moves toward a target 0.5 rad away. Expected: RUNNING goes to
// HOLD at once, resume is refused, the joints brake within the limiter's limits and the robot is
// at rest (stopped_rt: every |qd| <= 0.05 rad/s and the setpoint still) within 1 s, short of the
// target.
TEST_F(RunningController, AControlledStopHoldsThenReportsTheRobotAtRest) {
  std::vector<double> target = rig.home();
  target[0] += 0.5;
  rig.target(target, 1, seq++);
  rig.run_for(0.1);
  ASSERT_GT(std::abs(rig.qd[0]), 0.1);
  rig.controller->begin_stop_rt();
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Hold);
  EXPECT_FALSE(rig.controller->stopped_rt());
  rig.command(Verb::Resume, 1);
  const double at_rest_s = rig.run_until([&] { return rig.controller->stopped_rt(); }, 1.0);
  ASSERT_GT(at_rest_s, 0.0) << "not at rest within 1 s";
  EXPECT_EQ(rig.mode(), Mode::Hold) << "resume is refused while stopping";
  EXPECT_LT(rig.q[0], target[0] - 0.1);
  for (std::size_t j = 0; j < rig.n; ++j) EXPECT_LE(std::abs(rig.qd[j]), 0.05);
}

TEST_F(RunningController, ResetFaultReseedsFromTheMeasuredStateSoNothingJumps) {
  rig.command(Verb::Estop, 0);
  rig.cycle();
  rig.q[4] += 0.2;  // the arm was moved by hand while faulted
  rig.run_for(0.5);
  ASSERT_EQ(rig.mode(), Mode::Fault);
  rig.command(Verb::ResetFault, 0);
  ASSERT_GT(
      rig.run_until([&] { return rig.mode() == Mode::Idle && rig.firmware->enabled(4); }, 1.0),
      0.0);
  rig.run_for(0.05);
  const auto s = rig.state();
  for (std::size_t j = 0; j < rig.n; ++j) {
    ASSERT_NEAR(s.q_setpoint_rad[j], s.q_rad[j], 0.005) << "setpoint re-seeded at the measured q";
  }
  EXPECT_LT(std::abs(s.tau_command_Nm[4]), 0.2 * rig.config.joints[4].limits.torque_Nm);
  EXPECT_EQ(rig.state().fault_bits, 0U);
}

// Fault: joint 2 pushed 0.05 rad past its hard limit (an obstacle moving it at 1 rad/s, below
// the encoder's plausibility step), kept there, then let go the same way. Expected: FAULT
// (position_hard_limit); reset_fault refused (the state still outside) while it is held there;
// once the obstacle has withdrawn and the joint is inside and still, the same reset_fault is
// accepted into IDLE.
TEST_F(RunningController, ResetFaultIsRefusedWhileAJointIsOutsideItsRange) {
  const auto& lim = rig.config.joints[2].limits;
  const double start = rig.q[2], pushed_to = lim.position_max_rad + 0.05;
  constexpr double kStep_rad = 0.001;  // per cycle
  auto push_to = [&](double to) {
    while (std::abs(rig.q[2] - to) > kStep_rad / 2) {
      rig.q[2] += std::copysign(std::min(kStep_rad, std::abs(to - rig.q[2])), to - rig.q[2]);
      rig.qd[2] = 0.0;
      rig.cycle();
    }
  };
  push_to(pushed_to);
  ASSERT_EQ(rig.mode(), Mode::Fault);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::PositionHardLimit));
  rig.command(Verb::ResetFault, 0);
  push_to(pushed_to);
  rig.qd[2] = 0.0;
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Fault);
  EXPECT_EQ(rig.state().last_command_result,
            static_cast<int64_t>(safety::CommandResult::RefusedOutsideLimits));
  // CTRL_STATUS names why: the hard-limit check raises the fault again every cycle it is out.
  EXPECT_EQ(rig.state().reset_block, ResetBlock::CausePresent);
  EXPECT_EQ(rig.state().reset_block_code, FaultCode::PositionHardLimit);
  EXPECT_EQ(rig.state().reset_block_joint, 2);
  push_to(start);
  const double still_s = rig.run_until(
      [&] { return std::abs(rig.qd[2]) < 0.01 && rig.q[2] < lim.position_max_rad; }, 2.0);
  ASSERT_GT(still_s, 0.0);
  EXPECT_EQ(rig.state().reset_block, ResetBlock::None);
  rig.command(Verb::ResetFault, 0);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Idle)
      << safety::to_string(static_cast<safety::CommandResult>(rig.state().last_command_result));
}

}  // namespace
}  // namespace mtrf::rt

namespace mtrf::rt {
namespace {

// A loopback rig whose controller and plant both have the robot's gravity (MuJoCo), homed and
// RUNNING in session 1: the arm sags when the controller only damps.
struct GravityRig {
  LoopbackRig rig;
  MjcfModel model{rig.description.resolve_path(rig.description.models.kinematics_mjcf),
                  rig.description};
  MujocoGravity gravity{model}, plant_gravity{model};

  bool start_running() {
    rig.controller =
        std::make_unique<Controller>(rig.config, *rig.joint_bus, gravity, rig.channels);
    rig.plant_gravity = &plant_gravity;
    rig.q = rig.home();
    if (!rig.bring_up()) return false;
    rig.command(Verb::StartSession, 1);
    rig.cycle();
    return true;
  }
  // Joint targets that swing the arm sideways, out of the box (no IK clamp on this path), sent
  // every 100 cycles until the controller faults; the seconds it took (-1: no FAULT in 5 s).
  double swing_out_of_the_box() {
    std::vector<double> target = rig.home();
    target[0] += 1.5;
    for (int i = 0; i < 5000; ++i) {
      if (i % 100 == 0) rig.target(target, 1, seq++);
      rig.cycle();
      if (rig.mode() == Mode::Fault) return i * rig.config.period_s;
    }
    return -1.0;
  }
  // Swung out of the box, come to rest, reset into RECOVERING; false when a step of it fails.
  bool recovering_from_outside_the_box() {
    if (swing_out_of_the_box() <= 0.0 || run_until_still(20.0) <= 0.0) return false;
    rig.command(Verb::ResetFault, 0);
    rig.cycle();
    return rig.mode() == Mode::Recovering;
  }
  // A contact holds every arm joint where it is: the plant no longer moves them.
  void block_the_arm() {
    rig.blocked.assign(rig.n, 0);
    for (std::size_t j = 0; j < rig.n; ++j) rig.blocked[j] = rig.config.joints[j].arm ? 1 : 0;
  }
  // Runs until every joint is slower than half the recovery's start velocity; the seconds it
  // took (-1: not within `seconds`).
  double run_until_still(double seconds) {
    return rig.run_until(
        [&] {
          for (std::size_t j = 0; j < rig.n; ++j)
            if (std::abs(rig.qd[j]) > 0.5 * rig.config.recovery_start_velocity_max_rad_s)
              return false;
          return true;
        },
        seconds);
  }
  int64_t seq = 0;
};

// Fault: one motor never enables at start-up (its over-temperature cause persists), on a robot
// with gravity. Expected: during the bounded wait for it (startup_enable_timeout_cycles) every
// other joint, whose motor applies commands, is held where it was when it did, with gravity
// feed-forward: from the cycle the others are enabled no arm joint moves more than 0.1 rad (the
// torque-rate limit builds the shoulder's ~22 N·m in ~30 ms, while it sags) and, by the FAULT,
// every arm joint is back within 0.01 rad of where it was (unheld, the arm falls to its stops);
// the joint that never enabled gets no torque; then FAULT motor_fault naming it, and the others
// stay held (0.5 s after it, still within 0.01 rad).
TEST(ControllerStartup, JointsAlreadyEnabledAreHeldAgainstGravityWhileAnotherIsEnabled) {
  GravityRig g;
  LoopbackRig& rig = g.rig;
  rig.controller =
      std::make_unique<Controller>(rig.config, *rig.joint_bus, g.gravity, rig.channels);
  rig.plant_gravity = &g.plant_gravity;
  rig.q = rig.home();
  constexpr int kJoint = 9;  // a finger
  remake_firmware(rig, kJoint);
  std::vector<double> q_enabled;  // q when every other motor was enabled
  double worst_arm_move_rad = 0;
  int faulted_at = -1;
  for (int i = 1; i <= 1500 && faulted_at < 0; ++i) {
    rig.cycle();
    ASSERT_EQ(rig.state().tau_command_Nm[kJoint], 0.0) << "a torque to the joint never enabled";
    if (q_enabled.empty()) {
      bool others = true;
      for (std::size_t j = 0; j < rig.n; ++j)
        others =
            others && (static_cast<int>(j) == kJoint || rig.firmware->enabled(static_cast<int>(j)));
      if (others) q_enabled = rig.q;
      continue;
    }
    for (std::size_t j = 0; j < rig.n; ++j) {
      if (rig.description.joints[j].kind == robot::JointKind::arm)
        worst_arm_move_rad = std::max(worst_arm_move_rad, std::abs(rig.q[j] - q_enabled[j]));
    }
    if (rig.mode() == Mode::Fault) faulted_at = i;
  }
  ASSERT_FALSE(q_enabled.empty()) << "the other motors never enabled";
  ASSERT_GT(faulted_at, 0) << "start-up waited forever";
  EXPECT_LT(worst_arm_move_rad, 0.1);
  rig.run_for(0.5);  // the FAULT keeps holding them
  for (std::size_t j = 0; j < rig.n; ++j) {
    if (rig.description.joints[j].kind == robot::JointKind::arm) {
      EXPECT_LT(std::abs(rig.q[j] - q_enabled[j]), 0.01) << rig.description.joints[j].name;
    }
  }
  const auto events = rig.events();
  const auto e = std::find_if(events.begin(), events.end(),
                              [](const auto& x) { return x.code == FaultCode::MotorFault; });
  ASSERT_NE(e, events.end());
  EXPECT_EQ(e->joint, kJoint);
}

// Fault: a joint is past its hard range at power-on. Expected: the range check is armed in
// start-up: FAULT position_hard_limit naming that joint within the cycle after every joint has
// answered (listening is startup_listen_cycles = 5 cycles), before homing ever drives it.
TEST(ControllerStartup, AJointPastItsRangeAtPowerOnFaultsBeforeItIsDriven) {
  LoopbackRig rig;
  constexpr int kJoint = 8;
  rig.q[kJoint] = rig.description.joints[kJoint].limits.position_max_rad + 0.05;
  int faulted_at = -1;
  for (int i = 1; i <= 100 && faulted_at < 0; ++i) {
    rig.cycle();
    if (rig.mode() == Mode::Fault) faulted_at = i;
  }
  ASSERT_GT(faulted_at, 0) << "homed a joint that was past its range";
  EXPECT_LE(faulted_at, rig.config.startup_listen_cycles + 3);
  const auto events = rig.events();
  const auto e = std::find_if(events.begin(), events.end(),
                              [](const auto& x) { return x.code == FaultCode::PositionHardLimit; });
  ASSERT_NE(e, events.end());
  EXPECT_EQ(e->joint, kJoint);
}

TEST(ControllerWorkspace, FaultsWhenTheMeasuredEndEffectorLeavesTheBox) {
  GravityRig g;
  ASSERT_TRUE(g.start_running());
  LoopbackRig& rig = g.rig;
  ASSERT_GT(g.swing_out_of_the_box(), 0.0) << "never left the box?";
  const auto events = rig.events();
  std::string seen;
  for (const auto& e : events) seen += std::string(safety::to_string(e.code)) + " ";
  EXPECT_TRUE(has_event(events, FaultCode::Workspace)) << seen;
}

// Distance [m] of point p from the segment a-b.
double distance_from_segment(const double* p, const double* a, const double* b) {
  double ab[3], ap[3], ab2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) {
    ab[i] = b[i] - a[i];
    ap[i] = p[i] - a[i];
    ab2 += ab[i] * ab[i];
    t += ap[i] * ab[i];
  }
  t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (ap[i] - t * ab[i]) * (ap[i] - t * ab[i]);
  return std::sqrt(d2);
}

// Fault: the measured EE leaves the workspace box (arm swung sideways by joint targets), FAULT
// brakes the arm to a hold. Expected (docs/safety.md "Workspace recovery"): reset_fault while
// it still moves is refused, once still accepted into RECOVERING; the arm brings the EE straight
// back into the box (until it is inside the box shrunk by half recovery_inset_m), then straight
// to where it is at the home pose (no point of either leg farther than 3 cm from the line
// between its ends), with gravity feed-forward at recovery_limit_scale of its limits (no
// measured |qd| above half a joint's velocity limit) while the hand holds; targets sent
// meanwhile are not followed, and within 15 s the EE is within recovery_arrive_m + 1 cm of the
// home pose's, the mode IDLE (setpoint = measured q) and a new session starts.
TEST(ControllerWorkspace, AWorkspaceFaultResetsIntoAStraightMoveIntoTheBoxThenToItsHomePoint) {
  GravityRig g;
  ASSERT_TRUE(g.start_running());
  LoopbackRig& rig = g.rig;
  ASSERT_GT(g.swing_out_of_the_box(), 0.0);
  ASSERT_EQ(rig.state().fault_bits, safety::fault_bit(FaultCode::Workspace));
  // Refused while the arm still brakes (and CTRL_STATUS says so), accepted once still.
  rig.command(Verb::ResetFault, 0);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Fault);
  EXPECT_EQ(rig.state().reset_block, ResetBlock::MovingOutsideBox);
  ASSERT_GE(rig.state().reset_block_joint, 0);
  EXPECT_GT(std::abs(rig.qd[static_cast<std::size_t>(rig.state().reset_block_joint)]),
            rig.config.recovery_start_velocity_max_rad_s);
  ASSERT_GT(g.run_until_still(20.0), 0.0) << "the arm never came to rest";
  ASSERT_EQ(rig.state().fault_bits, safety::fault_bit(FaultCode::Workspace))
      << "the stop latched another fault";
  EXPECT_EQ(rig.state().reset_block, ResetBlock::None) << "still and only the box is left";
  rig.events();
  const std::vector<double> hand_at_reset = rig.q;
  rig.command(Verb::ResetFault, 0);
  rig.cycle();
  ASSERT_EQ(rig.mode(), Mode::Recovering)
      << safety::to_string(static_cast<safety::CommandResult>(rig.state().last_command_result));
  std::vector<double> away = rig.home();
  away[2] += 0.8;
  double peak_fraction = 0;                   // of the velocity limit, worst joint
  std::vector<std::array<double, 3>> path;    // the EE until it is inside the shrunk box ...
  std::vector<std::array<double, 3>> inward;  // ... and after
  auto inside = [&](const double* p, double inset_m) {
    for (std::size_t i = 0; i < 3; ++i)
      if (p[i] < rig.config.workspace_min_m[i] + inset_m ||
          p[i] > rig.config.workspace_max_m[i] - inset_m)
        return false;
    return true;
  };
  int cycles = 0;
  while (rig.mode() == Mode::Recovering && cycles < 15000) {
    if (cycles % 100 == 0) rig.target(away, 1, g.seq++);  // the old session's targets: ignored
    rig.cycle();
    ++cycles;
    std::array<double, 3> ee{};
    ASSERT_TRUE(g.gravity.ee_position_rt(ee.data()));
    if (path.empty() || !inside(path.back().data(), 0.5 * rig.config.recovery_inset_m)) {
      path.push_back(ee);
    } else {
      inward.push_back(ee);
    }
    for (std::size_t j = 0; j < rig.n; ++j) {
      peak_fraction =
          std::max(peak_fraction, std::abs(rig.qd[j]) / rig.config.joints[j].limits.velocity_rad_s);
    }
  }
  ASSERT_EQ(rig.mode(), Mode::Idle) << "after " << cycles << " cycles";
  EXPECT_LE(cycles * rig.config.period_s, 15.0);
  ASSERT_FALSE(inward.empty()) << "never inside the box";
  double off_line_m = 0;
  for (const auto* leg : {&path, &inward})
    for (const auto& p : *leg)
      off_line_m = std::max(
          off_line_m, distance_from_segment(p.data(), leg->front().data(), leg->back().data()));
  std::printf(
      "[ recovery ] loopback: RECOVERING -> IDLE in %.2f s, peak |qd| %.2f of the limit; the EE "
      "%.1f mm off its lines at most, from (%.3f %.3f %.3f) by (%.3f %.3f %.3f) to (%.3f %.3f "
      "%.3f)\n",
      cycles * rig.config.period_s, peak_fraction, off_line_m * 1e3, path.front()[0],
      path.front()[1], path.front()[2], path.back()[0], path.back()[1], path.back()[2],
      inward.back()[0], inward.back()[1], inward.back()[2]);
  EXPECT_LE(peak_fraction, 0.5);
  EXPECT_LE(off_line_m, 0.03);
  const auto events = rig.events();
  EXPECT_FALSE(has_event(events, FaultCode::TorqueClamp));
  double home_ee[3];
  {
    std::vector<double> tau(rig.n);
    MujocoGravity at_home(g.model);
    at_home.gravity_rt(rig.home().data(), tau.data());
    at_home.ee_position_rt(home_ee);
  }
  const auto& end = inward.back();
  EXPECT_LE(std::hypot(end[0] - home_ee[0], end[1] - home_ee[1], end[2] - home_ee[2]),
            rig.config.recovery_arrive_m + 0.01);
  for (std::size_t j = 0; j < rig.n; ++j) {
    if (!rig.config.joints[j].arm) {
      EXPECT_NEAR(rig.q[j], hand_at_reset[j], 0.02) << rig.description.joints[j].name;
    }
    EXPECT_NEAR(rig.state().q_setpoint_rad[j], rig.state().q_rad[j], 0.005);
  }
  rig.run_for(0.5);
  EXPECT_EQ(rig.mode(), Mode::Idle);
  rig.command(Verb::StartSession, 2);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Running);
  EXPECT_EQ(rig.state().fault_bits, 0U);
}

// Fault: as above, but a contact holds the arm where the reset found it (the plant does not move
// its arm joints). Expected: the move into the box asks for no more than one
// Cartesian step past where the arm is (no arm joint's setpoint more than 0.05 rad from its
// measured q) while it tries; after recovery_stall_s without progress it turns to the move home
// (an arm setpoint leads by more than 0.1 rad, toward home, within 1 s more); not arrived within
// recovery_timeout_s, FAULT workspace again.
TEST(ControllerWorkspace, AMoveIntoTheBoxThatAContactBlocksTurnsToTheMoveHome) {
  GravityRig g;
  ASSERT_TRUE(g.start_running());
  LoopbackRig& rig = g.rig;
  ASSERT_TRUE(g.recovering_from_outside_the_box());
  const std::vector<double> held = rig.q;
  g.block_the_arm();
  double worst_lead_rad = 0;
  int turned_at = -1;
  const int stall_cycles = static_cast<int>(rig.config.recovery_stall_s / rig.config.period_s);
  for (int i = 1; i <= stall_cycles + 1000 && turned_at < 0; ++i) {
    rig.cycle();
    ASSERT_EQ(rig.mode(), Mode::Recovering);
    for (std::size_t j = 0; j < rig.n && turned_at < 0; ++j) {
      if (!rig.config.joints[j].arm) continue;
      const double lead = rig.state().q_setpoint_rad[j] - held[j];
      if (std::abs(lead) > 0.1 && lead * (rig.home()[j] - held[j]) > 0) turned_at = i;
      if (i < stall_cycles) worst_lead_rad = std::max(worst_lead_rad, std::abs(lead));
    }
  }
  ASSERT_GT(turned_at, 0) << "never turned to the move home";
  EXPECT_LE(worst_lead_rad, 0.05) << "pressed on past one step while it tried the way in";
  EXPECT_GE(turned_at, stall_cycles);
  const double faulted_s =
      rig.run_until([&] { return rig.mode() == Mode::Fault; }, rig.config.recovery_timeout_s);
  EXPECT_GT(faulted_s, 0.0);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::Workspace));
}

// Fault: as above, but once the EE is back inside the box a contact holds the arm there (the
// plant does not move its arm joints). Expected: the move to the home point stalls and
// RECOVERING ends where the arm is: IDLE after recovery_stall_s and within 15 s (the EE inside
// the box, no FAULT), the setpoint at the measured q, the arm not home.
TEST(ControllerWorkspace, AMoveThatAContactBlocksInsideTheBoxEndsInIdleWhereTheArmIs) {
  GravityRig g;
  ASSERT_TRUE(g.start_running());
  LoopbackRig& rig = g.rig;
  ASSERT_TRUE(g.recovering_from_outside_the_box());
  const double inset_m = 0.5 * rig.config.recovery_inset_m;
  const double in_s = rig.run_until(
      [&] {
        double ee[3];
        g.gravity.ee_position_rt(ee);
        for (std::size_t i = 0; i < 3; ++i)
          if (ee[i] < rig.config.workspace_min_m[i] + inset_m ||
              ee[i] > rig.config.workspace_max_m[i] - inset_m)
            return false;
        return true;
      },
      15.0);
  ASSERT_GT(in_s, 0.0) << "the EE never came into the box";
  g.block_the_arm();
  const std::vector<double> held = rig.q;
  const double idle_s = rig.run_until([&] { return rig.mode() != Mode::Recovering; }, 15.0);
  ASSERT_GT(idle_s, 0.0) << "still RECOVERING";
  EXPECT_GE(idle_s, rig.config.recovery_stall_s);
  EXPECT_EQ(rig.mode(), Mode::Idle);
  EXPECT_EQ(rig.state().fault_bits, 0U);
  double farthest_from_home_rad = 0;
  for (std::size_t j = 0; j < rig.n; ++j) {
    EXPECT_NEAR(rig.state().q_setpoint_rad[j], rig.state().q_rad[j], 1e-9);
    if (rig.config.joints[j].arm) {
      EXPECT_EQ(rig.q[j], held[j]);
      farthest_from_home_rad = std::max(farthest_from_home_rad, std::abs(rig.q[j] - rig.home()[j]));
    }
  }
  EXPECT_GT(farthest_from_home_rad, 0.1);
}

// Fault: every frame on the buses lost for 30 ms, longer than the motors' 25 ms command
// watchdog, with the arm under gravity. Expected: FAULT (reply_timeout) within 6 cycles; the
// motors latch COMMAND_TIMEOUT and go limp; once the bus is back the controller clears the
// latches by itself within 50 ms and holds with gravity feed-forward: over the next 2 s no
// joint leaves its hard range, the arm sags by less than 0.05 rad on any joint and comes to
// rest; reset_fault is then accepted into IDLE with no gap in torque, and a new session runs.
TEST(ControllerFaultHold, MotorsLatchedByACommandGapAreReEnabledIntoAHold) {
  GravityRig g;
  ASSERT_TRUE(g.start_running());
  LoopbackRig& rig = g.rig;
  rig.run_for(0.2);
  const std::vector<double> before = rig.q;
  rig.frames_lost = true;
  int faulted_at = -1;
  for (int i = 1; i <= 30; ++i) {
    rig.cycle();
    if (faulted_at < 0 && rig.mode() == Mode::Fault) faulted_at = i;
  }
  rig.frames_lost = false;
  ASSERT_GT(faulted_at, 0);
  EXPECT_LE(faulted_at, 6);
  EXPECT_TRUE(has_event(rig.events(), FaultCode::ReplyTimeout));
  rig.run_for(0.002);  // the first replies after the gap
  bool latched = false;
  for (std::size_t j = 0; j < rig.n; ++j)
    latched = latched || (rig.state().motor_faults[j] & hw::protocol::fault::kCommandTimeout) != 0;
  ASSERT_TRUE(latched) << "the gap should have outlasted the motors' watchdog";
  const double cleared_s = rig.run_until(
      [&] {
        for (std::size_t j = 0; j < rig.n; ++j)
          if ((rig.state().motor_faults[j] & kBadMotorBits) != 0) return false;
        return true;
      },
      0.05);
  EXPECT_GT(cleared_s, 0.0) << "the latches were not cleared";
  double worst_sag = 0;
  for (int i = 0; i < 2000; ++i) {
    rig.cycle();
    for (std::size_t j = 0; j < rig.n; ++j) {
      const auto& lim = rig.config.joints[j].limits;
      ASSERT_GE(rig.q[j], lim.position_min_rad) << rig.description.joints[j].name;
      ASSERT_LE(rig.q[j], lim.position_max_rad) << rig.description.joints[j].name;
      if (rig.config.joints[j].arm) worst_sag = std::max(worst_sag, std::abs(rig.q[j] - before[j]));
    }
  }
  EXPECT_LT(worst_sag, 0.05);
  for (std::size_t j = 0; j < rig.n; ++j) EXPECT_LT(std::abs(rig.qd[j]), 0.01);
  EXPECT_EQ(rig.mode(), Mode::Fault);
  rig.command(Verb::ResetFault, 0);
  rig.cycle();
  ASSERT_EQ(rig.mode(), Mode::Idle)
      << safety::to_string(static_cast<safety::CommandResult>(rig.state().last_command_result));
  rig.command(Verb::StartSession, 2);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Running);
  EXPECT_EQ(rig.state().fault_bits, 0U);
}

// Fault: the arm swung out of the box by real motion (joint targets), then a 10 ms frame loss:
// a FAULT with two latched causes (workspace, reply_timeout) and the EE outside the box.
// Expected: no person needed. Once the replies are back and the hold has brought the arm to
// rest (within 5 s), reset_fault is accepted into RECOVERING, which brings the arm home within
// 15 s, then IDLE and a new session RUNNING.
TEST(ControllerFaultHold, AMultiCauseFaultOutsideTheBoxRecoversToRunning) {
  GravityRig g;
  ASSERT_TRUE(g.start_running());
  LoopbackRig& rig = g.rig;
  ASSERT_GT(g.swing_out_of_the_box(), 0.0);
  rig.frames_lost = true;
  rig.run_for(0.01);
  rig.frames_lost = false;
  ASSERT_GT(g.run_until_still(5.0), 0.0) << "the hold never came to rest";
  const uint64_t both =
      safety::fault_bit(FaultCode::Workspace) | safety::fault_bit(FaultCode::ReplyTimeout);
  ASSERT_EQ(rig.state().fault_bits & both, both);
  rig.command(Verb::ResetFault, 0);
  rig.cycle();
  ASSERT_EQ(rig.mode(), Mode::Recovering)
      << safety::to_string(static_cast<safety::CommandResult>(rig.state().last_command_result));
  const double home_s = rig.run_until([&] { return rig.mode() != Mode::Recovering; }, 15.0);
  ASSERT_GT(home_s, 0.0);
  ASSERT_EQ(rig.mode(), Mode::Idle);
  rig.command(Verb::StartSession, 2);
  rig.cycle();
  EXPECT_EQ(rig.mode(), Mode::Running);
}

}  // namespace
}  // namespace mtrf::rt
