// Fault injection end to end (docs/design.md §8, docs/safety.md): sim_bridge injects each fault on
// SIM_COMMAND, the unchanged rt_controller must react as docs/safety.md says, within its deadline,
// and recover through the documented path (clear the cause, reset_fault -> IDLE). Real processes,
// lockstep over the shared-memory buses, host over UDP multicast in a private namespace.
//
// Deadlines are checked in controller cycles from CTRL_STATUS (published every 10 cycles), so a
// "within N cycles" here has a resolution of 10 cycles; the exact per-cycle deadlines are
// asserted by tests/rt_controller/controller_test.cpp.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "host_fixture.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf {
namespace {

using namespace std::chrono_literals;
using testing::Host;
using testing::kUrl;
using testing::log_path;
using S = sim_command_t;
using C = controller_status_t;

class SimFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
    d = robot::load_description(root + "/config/robots/dhand_sawyer.yaml");
    host = std::make_unique<Host>(d);
    sim = std::make_unique<testing::Process>(
        std::vector<std::string>{MTRF_SIM_BRIDGE, "--robot", d.source_path, "--scene",
                                 root + "/models/scenes/valve.xml", "--lockstep", "--lcm-url",
                                 kUrl},
        log_path("faults_sim"));
    ctrl = std::make_unique<testing::Process>(
        std::vector<std::string>{MTRF_RT_CONTROLLER, "--robot", d.source_path, "--bus", "shm",
                                 "--lockstep", "--no-auth", "--lcm-url", kUrl},
        log_path("faults_ctrl"));
    ASSERT_TRUE(wait_mode(C::MODE_IDLE, 30s)) << ctrl->log();
  }
  void TearDown() override {
    if (!host) return;
    // No fault may make the robot exceed a limit (docs/design.md §6): the measured torque stays
    // within each joint's torque limit and the measured position within its hard range (1 mrad
    // of MuJoCo joint-limit compliance allowed), in every STATE the controller published.
    EXPECT_GT(host->states, 0) << host->state_rejected;
    EXPECT_LE(host->worst_torque_excess_Nm, 0.0) << host->worst_joint;
    EXPECT_LE(host->worst_position_excess_rad, 1e-3) << host->worst_joint;
  }
  bool wait_mode(int8_t mode, std::chrono::milliseconds timeout) {
    return host->spin_until([&] { return host->status && host->status->mode == mode; }, timeout);
  }
  // Injects `fault` and returns the controller cycles from the last status before it to the first
  // status showing FAULT (or -1 if none within 10 s).
  int64_t cycles_to_fault(int8_t fault, const std::string& target, double value,
                          double duration_s) {
    host->spin(30ms);
    const int64_t before = host->status->cycles;
    host->sim(S::VERB_INJECT_FAULT, fault, target, value, duration_s);
    if (!wait_mode(C::MODE_FAULT, 10s)) return -1;
    return host->status->cycles - before;
  }
  // Clears the cause, resets the fault and expects IDLE.
  void recover(int8_t fault, const std::string& target) {
    host->sim(S::VERB_CLEAR_FAULT, fault, target, 0, 0);
    host->spin(50ms);
    // reset_fault is refused (and must be sent again) while the measured state is outside a hard
    // limit or a reply is missing in the cycle it arrives; an operator retries, so does this test,
    // at most 3 times.
    for (int attempt = 0; attempt < 3; ++attempt) {
      host->command(command_t::VERB_RESET_FAULT, 0);
      if (wait_mode(C::MODE_IDLE, 2s)) break;
      ++reset_retries;
    }
    std::string outside;
    if (host->obs) {
      for (std::size_t j = 0; j < d.joints.size(); ++j) {
        const auto& l = d.joints[j].limits;
        const double q = host->obs->q[j], qd = host->obs->qd[j];
        if (q < l.position_min_rad || q > l.position_max_rad ||
            std::abs(qd) > 1.5 * l.velocity_rad_s) {
          outside +=
              d.joints[j].name + " q=" + std::to_string(q) + " qd=" + std::to_string(qd) + "; ";
        }
      }
    }
    ASSERT_TRUE(wait_mode(C::MODE_IDLE, 10s))
        << "events: " <<
        [&] {
          std::string all;
          for (const auto& e : host->events) all += e + "; ";
          return all;
        }()
        << "\noutside: " << outside << " not back to IDLE after reset_fault: mode "
        << int{host->status->mode} << ", fault bits " << host->status->fault_bits
        << ", worst reply joint " << host->status->worst_reply_joint
        << ", the controller: " << host->status->reset_blocked << "\n"
        << ctrl->log() << sim->log();
    EXPECT_EQ(host->status->fault_bits, 0);
    RecordProperty("reset_retries", reset_retries);
  }
  // Waits until the controller has run `cycles` more control cycles (virtual time in lockstep).
  bool run_cycles(int64_t cycles) {
    const int64_t until = host->status->cycles + cycles;
    return host->spin_until([&] { return host->status->cycles >= until; }, 60s);
  }
  int reset_retries = 0;
  bool fault_bit(int16_t code) const {
    return (host->status->fault_bits & (int64_t{1} << code)) != 0;
  }

  const std::string root = MTRF_SOURCE_DIR;
  robot::Description d;
  std::unique_ptr<Host> host;
  std::unique_ptr<testing::Process> sim, ctrl;
};

// A driver fault is a person's (docs/safety.md "What a person must do"): CTRL_STATUS attention
// names the joint and what to do, and so does the SAFETY_EVENT that raised it.
TEST_F(SimFaults, MotorDriverFaultFaultsWithinTwoStatusPeriodsAndResets) {
  const int64_t cycles = cycles_to_fault(S::FAULT_MOTOR_FAULT, "mf_j2", 0, 0);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 30);
  EXPECT_TRUE(fault_bit(safety_event_t::CODE_MOTOR_FAULT));
  host->spin_until([&] { return !host->status->attention.empty(); }, 1s);
  EXPECT_EQ(host->status->attention,
            "motor_fault on joint 'mf_j2': check the motor's driver, encoder and supply");
  EXPECT_NE(std::find_if(host->events.begin(), host->events.end(),
                         [](const std::string& e) {
                           return e.find("motor_fault on joint 'mf_j2': a person must check") !=
                                  std::string::npos;
                         }),
            host->events.end());
  recover(S::FAULT_MOTOR_FAULT, "mf_j2");
  EXPECT_EQ(host->status->attention, "") << "nothing for a person once reset";
}

TEST_F(SimFaults, BusOffFaultsOnMissingRepliesAndRecoversWhenTheBusReturns) {
  const int64_t cycles = cycles_to_fault(S::FAULT_BUS_OFF, "fingers12", 0, 0.05);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 30) << "reply timeout after 5 missing cycles";
  EXPECT_TRUE(fault_bit(safety_event_t::CODE_REPLY_TIMEOUT));
  host->spin(100ms);  // the 50 ms bus-off has expired by itself
  recover(S::FAULT_ALL, "");
}

// Fault: a bus silent until cleared. Reaction: FAULT (reply_timeout); while it lasts CTRL_STATUS
// says why a reset_fault would be refused, naming a joint on that bus, within 0.5 s; once the bus
// is back and the reset accepted, it says nothing.
TEST_F(SimFaults, WhileABusIsSilentCtrlStatusSaysWhyAResetWouldBeRefused) {
  ASSERT_GE(cycles_to_fault(S::FAULT_BUS_OFF, "fingers12", 0, 0), 0) << ctrl->log();
  ASSERT_TRUE(host->spin_until([&] { return !host->status->reset_blocked.empty(); }, 500ms));
  const std::string why = host->status->reset_blocked;
  const std::string lead = "joint '", tail = "' did not reply this cycle";
  ASSERT_EQ(why.rfind(lead, 0), 0U) << why;
  ASSERT_GT(why.size(), lead.size() + tail.size()) << why;
  ASSERT_EQ(why.substr(why.size() - tail.size()), tail) << why;
  const std::string joint = why.substr(lead.size(), why.size() - lead.size() - tail.size());
  const auto named = std::find_if(d.joints.begin(), d.joints.end(),
                                  [&](const robot::Joint& j) { return j.name == joint; });
  ASSERT_NE(named, d.joints.end()) << why;
  EXPECT_EQ(named->bus, "fingers12") << why;
  recover(S::FAULT_ALL, "");
  EXPECT_EQ(host->status->reset_blocked, "");
}

// Fault: sim_bridge stopped (SIGSTOP) for 1.5 s of wall time, three times, with the controller
// in IDLE (lockstep). Expected: the controller waits for its replies, as the sim is its clock: no
// FAULT, still IDLE, not one control cycle run during a stall, and the cycles go on after it; a
// loaded machine slows a lockstep run down but does not change it.
TEST_F(SimFaults, ALockstepSimThatStallsIsWaitedForNotFaultedOn) {
  for (int stall = 0; stall < 3; ++stall) {
    ASSERT_TRUE(run_cycles(200));
    sim->signal(SIGSTOP);
    host->spin(50ms);  // the status of the cycle the sim stopped in
    const int64_t stopped_at = host->status->cycles;
    host->spin(1450ms);
    EXPECT_LE(host->status->cycles, stopped_at + 10) << "cycles ran without the sim";
    sim->signal(SIGCONT);
    ASSERT_TRUE(run_cycles(200)) << "the cycles did not go on after the stall";
    EXPECT_EQ(host->status->mode, C::MODE_IDLE) << "stall " << stall;
    EXPECT_EQ(host->status->fault_bits, 0) << "stall " << stall << ": " << ctrl->log();
  }
}

TEST_F(SimFaults, EncoderSpikeFaultsAndResetsAfterTheEncoderIsBack) {
  const int64_t cycles = cycles_to_fault(S::FAULT_ENCODER_SPIKE, "arm_j3", 0.3, 0);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 30);
  EXPECT_TRUE(fault_bit(safety_event_t::CODE_ENCODER_SPIKE));
  recover(S::FAULT_ENCODER_SPIKE, "arm_j3");
}

// Fault: the e-stop chain cuts every drive's power. Reaction: FAULT (motor_fault) within 30
// cycles; the arm's holding brakes keep every arm joint within 1 mrad of where it was for the
// 2 s the power stays off (docs/safety.md "Stop categories"); reset once power is back.
TEST_F(SimFaults, EstopCutsMotorPowerFaultsAndTheBrakesHoldTheArm) {
  ASSERT_TRUE(run_cycles(10));
  const std::vector<double> q0 = host->q_measured;
  ASSERT_EQ(q0.size(), d.joints.size());
  const int64_t cycles = cycles_to_fault(S::FAULT_ESTOP, "", 0, 0);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 30);
  EXPECT_TRUE(fault_bit(safety_event_t::CODE_MOTOR_FAULT)) << "UNDER_VOLTAGE on every drive";
  ASSERT_TRUE(run_cycles(2000));
  for (int j : d.arm_joints()) {
    const auto k = static_cast<std::size_t>(j);
    EXPECT_NEAR(host->q_measured[k], q0[k], 0.001) << d.joints[k].name << " braked";
  }
  recover(S::FAULT_ESTOP, "");
}

TEST_F(SimFaults, MocapDropoutMarksTheObjectInvalidThenValidAgain) {
  ASSERT_TRUE(host->spin_until([&] { return host->obs && host->obs->object_valid == 1; }, 10s));
  host->sim(S::VERB_INJECT_FAULT, S::FAULT_MOCAP_DROPOUT, "", 0, 0);
  ASSERT_TRUE(host->spin_until([&] { return host->obs && host->obs->object_valid == 0; }, 10s));
  EXPECT_EQ(host->status->mode, C::MODE_IDLE) << "stale mocap does not move or fault the robot";
  host->sim(S::VERB_CLEAR_FAULT, S::FAULT_MOCAP_DROPOUT, "", 0, 0);
  ASSERT_TRUE(host->spin_until([&] { return host->obs && host->obs->object_valid == 1; }, 10s));
}

TEST_F(SimFaults, CorruptedRepliesAreRefusedAndTheControllerFaultsOnMissingReplies) {
  // Every reply on the bus arrives with one flipped payload bit. A flip in a joint's rolling
  // counter gets the frame refused (protocol §6.3), so replies go missing; a flip in a position,
  // velocity or torque field passes the counter and the hard-limit or spike check faults on it.
  // Either way the controller faults. The bus's corrupted readings are not limit excesses of the
  // robot (TearDown), so they are excused until the fault is cleared and the controller is back
  // in IDLE; the STATEs after that are judged again.
  host->excuse_readings_of(d.joints_on_bus(d.bus_index("fingers34").value()));
  const int64_t cycles = cycles_to_fault(S::FAULT_FRAME_CORRUPT, "fingers34", 1.0, 0);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 60);
  recover(S::FAULT_FRAME_CORRUPT, "fingers34");
  host->stop_excusing();
  ASSERT_TRUE(run_cycles(200)) << "clean STATEs for TearDown to judge";
}

TEST_F(SimFaults, RareFrameLossIsRiddenThroughWithoutAFault) {
  host->sim(S::VERB_INJECT_FAULT, S::FAULT_FRAME_DROP, "", 0.02, 0);
  host->spin(30ms);
  const int64_t start = host->status->cycles;
  ASSERT_TRUE(host->spin_until([&] { return host->status->cycles > start + 20000; }, 60s));
  EXPECT_EQ(host->status->mode, C::MODE_IDLE) << "2 % loss never makes 5 consecutive misses here";
  host->sim(S::VERB_CLEAR_FAULT, S::FAULT_FRAME_DROP, "", 0, 0);
}

TEST_F(SimFaults, PushedObjectStaysInsideTheArena) {
  ASSERT_TRUE(host->spin_until([&] { return host->obs && host->obs->object_valid == 1; }, 10s));
  const double x0 = host->obs->object_pos[0];
  host->sim(S::VERB_INJECT_FAULT, S::FAULT_OBJECT_PUSH, "", 2.0, 0);
  const int64_t step0 = host->obs->step;
  ASSERT_TRUE(host->spin_until([&] { return host->obs->step > step0 + 20; }, 20s));
  EXPECT_GT(host->obs->object_pos[0], x0 + 0.05) << "the object moved away";
  // models/scenes/arena.xml: interior x 0.35..1.0 m, y -0.45..0.45 m.
  EXPECT_LT(host->obs->object_pos[0], 1.0);
  EXPECT_GT(host->obs->object_pos[2], -0.01) << "still on the table";
}

// Fault: every frame the motors of bus fingers12 receive arrives 12 ms late (SIM_COMMAND
// FAULT_FRAME_DELAY). No command arrives for 12 cycles, so no reply either: longer than the
// controller's reply deadline (reply_missing_cycles = 5), shorter than the 25 ms motor watchdog.
// Expected reaction (docs/safety.md, code 10): FAULT reply_timeout at the 5th missing cycle
// (<= 30 cycles at the status resolution). The motors bridge the gap on their last command and
// then get the (late) damping commands, so none latches COMMAND_TIMEOUT: no motor_fault.
// Recovery: the delay is cleared, reset_fault -> IDLE. No STATE exceeds a limit (TearDown).
TEST_F(SimFaults, FrameDelayBelowTheMotorWatchdogFaultsOnMissingRepliesAndResets) {
  const double delay_s = 0.012;
  ASSERT_GT(delay_s * d.rates.control_hz, d.watchdogs.reply_missing_cycles);
  ASSERT_LT(delay_s * 1000.0, d.watchdogs.motor_timeout_ms);
  const int64_t cycles = cycles_to_fault(S::FAULT_FRAME_DELAY, "fingers12", delay_s, 0);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 30) << "reply timeout after 5 missing cycles";
  RecordProperty("cycles_to_fault", static_cast<int>(cycles));
  EXPECT_TRUE(fault_bit(safety_event_t::CODE_REPLY_TIMEOUT));
  // 200 cycles in FAULT: the delayed commands have long reached the motors.
  ASSERT_TRUE(run_cycles(200));
  EXPECT_FALSE(fault_bit(safety_event_t::CODE_MOTOR_FAULT))
      << "a 12 ms gap is inside the 25 ms motor watchdog: no motor may latch COMMAND_TIMEOUT";
  recover(S::FAULT_FRAME_DELAY, "fingers12");
}

// Fault: a 30 ms frame delay on fingers12, longer than the 25 ms motor watchdog.
// Expected reaction: FAULT reply_timeout at the 5th missing cycle (<= 30 cycles), then the
// motors' fail-safe (docs/safety.md "Motor side"): 25 ms without a command latches
// COMMAND_TIMEOUT, zero torque, the fingers go limp; the late replies carry the bit, so
// motor_fault shows within 50 cycles of the FAULT. The FAULT's hold (docs/safety.md "Stop
// categories") clears the latches by itself on a bus that answers: once the delay is cleared,
// ff_j0, which gravity pulls toward its stop while limp, is held within 0.05 rad of where it was
// when the latch showed and never reaches its stop (0.1 rad of it); no joint leaves its hard
// range (TearDown, 1 mrad). Recovery: reset_fault -> IDLE.
TEST_F(SimFaults, FrameDelayBeyondTheMotorWatchdogIsHeldOnceTheBusIsBack) {
  const double delay_s = 0.030;
  ASSERT_GT(delay_s * 1000.0, d.watchdogs.motor_timeout_ms);
  const int64_t cycles = cycles_to_fault(S::FAULT_FRAME_DELAY, "fingers12", delay_s, 0);
  ASSERT_GE(cycles, 0) << ctrl->log();
  EXPECT_LE(cycles, 30) << "reply timeout after 5 missing cycles";
  const int64_t faulted_at = host->status->cycles;
  ASSERT_TRUE(host->spin_until([&] { return fault_bit(safety_event_t::CODE_MOTOR_FAULT); }, 10s));
  EXPECT_LE(host->status->cycles - faulted_at, 50) << "COMMAND_TIMEOUT latched 25 ms after the "
                                                      "last command, seen with the late replies";
  RecordProperty("cycles_to_motor_fault", static_cast<int>(host->status->cycles - faulted_at));
  const std::size_t ff_j0 = static_cast<std::size_t>(d.joint_index("ff_j0").value());
  ASSERT_TRUE(host->obs);
  const double latched_at_rad = host->obs->q[ff_j0];
  host->sim(S::VERB_CLEAR_FAULT, S::FAULT_FRAME_DELAY, "fingers12", 0, 0);
  ASSERT_TRUE(run_cycles(500));
  const double moved_rad = std::abs(host->obs->q[ff_j0] - latched_at_rad);
  std::printf("[ hold ] ff_j0 moved %.4f rad after the latch, nearest limit %.3f rad\n", moved_rad,
              host->nearest_limit_of(ff_j0));
  EXPECT_LT(moved_rad, 0.05) << "not held where the latch found it";
  EXPECT_GT(host->nearest_limit_of(ff_j0), 0.1) << "the finger fell onto its stop";
  EXPECT_EQ(host->status->mode, C::MODE_FAULT);
  recover(S::FAULT_FRAME_DELAY, "fingers12");
}

}  // namespace
}  // namespace mtrf
