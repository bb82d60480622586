#include "mtrf/safety/mode_machine.hpp"

#include <gtest/gtest.h>

#include "mtrf/safety/watchdogs.hpp"

namespace mtrf::safety {
namespace {

constexpr int64_t kMs = 1'000'000;  // ns

class ModeMachineTest : public ::testing::Test {
 protected:
  void start(int64_t session) {
    m.homing_done_rt(events);
    ASSERT_EQ(m.command_rt(Verb::StartSession, session, true, events), CommandResult::Accepted);
    ASSERT_EQ(m.mode(), Mode::Running);
  }
  ModeMachine m;
  EventList events;
};

TEST_F(ModeMachineTest, StartsInInitAndRefusesSessionsUntilHomed) {
  EXPECT_EQ(m.mode(), Mode::Init);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 1, true, events), CommandResult::RefusedMode);
  m.homing_done_rt(events);
  EXPECT_EQ(m.mode(), Mode::Idle);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 1, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Running);
  EXPECT_EQ(m.session_id(), 1);
}

TEST_F(ModeMachineTest, HoldsWithin200msOfTheLastValidActionAndSafeIdlesAt2s) {
  start(7);
  ActionWatchdog watchdog(200 * kMs, 2000 * kMs);
  watchdog.arm_rt(0);
  // 1 kHz cycles: the mode must change on the first cycle at or past each deadline.
  int64_t hold_at = -1;
  int64_t safe_idle_at = -1;
  for (int64_t t = 0; t <= 2500 * kMs; t += kMs) {
    m.action_age_rt(watchdog.check_rt(t), events);
    if (hold_at < 0 && m.mode() == Mode::Hold) hold_at = t;
    if (safe_idle_at < 0 && m.mode() == Mode::SafeIdle) safe_idle_at = t;
  }
  EXPECT_EQ(hold_at, 200 * kMs);
  EXPECT_EQ(safe_idle_at, 2000 * kMs);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].code, FaultCode::ActionTimeout);
  EXPECT_EQ(events[0].mode_after, Mode::Hold);
  EXPECT_EQ(events[1].code, FaultCode::ActionLost);
  EXPECT_EQ(events[1].mode_after, Mode::SafeIdle);
  EXPECT_EQ(m.session_id(), 0) << "SAFE_IDLE ends the session";
}

TEST_F(ModeMachineTest, ResumeReturnsToRunningOnlyForTheSameSession) {
  start(3);
  m.action_age_rt(ActionAge::Stale, events);
  ASSERT_EQ(m.mode(), Mode::Hold);
  EXPECT_EQ(m.command_rt(Verb::Resume, 4, true, events), CommandResult::RefusedSession);
  EXPECT_EQ(m.mode(), Mode::Hold);
  EXPECT_EQ(m.command_rt(Verb::Resume, 3, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Running);
}

TEST_F(ModeMachineTest, ANewSessionAfterSafeIdleNeedsANewerId) {
  start(5);
  m.action_age_rt(ActionAge::Lost, events);
  ASSERT_EQ(m.mode(), Mode::SafeIdle);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 5, true, events), CommandResult::RefusedSession);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 4, true, events), CommandResult::RefusedSession);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 6, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Running);
}

TEST_F(ModeMachineTest, AFaultLatchesFromEveryModeUntilResetInsideLimits) {
  for (Mode before : {Mode::Init, Mode::Idle, Mode::Running, Mode::Hold, Mode::SafeIdle}) {
    ModeMachine mm;
    EventList ev;
    if (before != Mode::Init) mm.homing_done_rt(ev);
    if (before == Mode::Running || before == Mode::Hold || before == Mode::SafeIdle) {
      ASSERT_EQ(mm.command_rt(Verb::StartSession, 1, true, ev), CommandResult::Accepted);
    }
    if (before == Mode::Hold) mm.action_age_rt(ActionAge::Stale, ev);
    if (before == Mode::SafeIdle) mm.action_age_rt(ActionAge::Lost, ev);
    ASSERT_EQ(mm.mode(), before);
    Event cause;
    cause.code = FaultCode::ReplyTimeout;
    cause.joint = 4;
    mm.fault_rt(cause, ev);
    EXPECT_EQ(mm.mode(), Mode::Fault) << to_string(before);
    EXPECT_EQ(ev[ev.size() - 1].mode_before, before);
    EXPECT_EQ(ev[ev.size() - 1].joint, 4);
    // Latched: nothing but reset_fault leaves FAULT.
    mm.homing_done_rt(ev);
    EXPECT_EQ(mm.command_rt(Verb::StartSession, 9, true, ev), CommandResult::RefusedMode);
    EXPECT_EQ(mm.command_rt(Verb::Resume, 1, true, ev), CommandResult::RefusedMode);
    mm.action_age_rt(ActionAge::Fresh, ev);
    EXPECT_EQ(mm.mode(), Mode::Fault);
    EXPECT_EQ(mm.command_rt(Verb::ResetFault, 0, false, ev), CommandResult::RefusedOutsideLimits);
    EXPECT_EQ(mm.mode(), Mode::Fault);
    EXPECT_EQ(mm.command_rt(Verb::ResetFault, 0, true, ev), CommandResult::Accepted);
    EXPECT_EQ(mm.mode(), Mode::Idle);
    EXPECT_EQ(mm.fault_bits(), 0U);
  }
}

TEST_F(ModeMachineTest, EstopFaultsImmediatelyAndRecordsItsCause) {
  start(1);
  EXPECT_EQ(m.command_rt(Verb::Estop, 0, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Fault);
  EXPECT_EQ(m.fault_bits(), fault_bit(FaultCode::Estop));
  Event second;
  second.code = FaultCode::MotorFault;
  m.fault_rt(second, events);
  EXPECT_EQ(m.fault_bits(), fault_bit(FaultCode::Estop) | fault_bit(FaultCode::MotorFault));
}

// docs/safety.md "Workspace recovery": a workspace-only FAULT whose joints are inside and still
// resets into RECOVERING, which takes no session and no resume, and ends in IDLE.
TEST_F(ModeMachineTest, AWorkspaceOnlyFaultResetsIntoRecoveringWhichEndsInIdle) {
  start(3);
  Event cause;
  cause.code = FaultCode::Workspace;
  m.fault_rt(cause, events);
  ASSERT_EQ(m.mode(), Mode::Fault);
  EXPECT_EQ(m.command_rt(Verb::ResetFault, 0, ResetCheck::Outside, events),
            CommandResult::RefusedOutsideLimits);
  EXPECT_EQ(m.command_rt(Verb::ResetFault, 0, ResetCheck::WorkspaceOnly, events),
            CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Recovering);
  EXPECT_EQ(m.fault_bits(), 0U);
  EXPECT_EQ(m.session_id(), 0) << "the session ended with the FAULT";
  // While the arm moves by itself nothing else is accepted but estop and shutdown.
  EXPECT_EQ(m.command_rt(Verb::StartSession, 4, true, events), CommandResult::RefusedMode);
  EXPECT_EQ(m.command_rt(Verb::Resume, 3, true, events), CommandResult::RefusedMode);
  EXPECT_EQ(m.command_rt(Verb::Hold, 3, true, events), CommandResult::RefusedMode);
  EXPECT_EQ(m.command_rt(Verb::ResetFault, 0, true, events), CommandResult::RefusedMode);
  m.action_age_rt(ActionAge::Lost, events);
  m.homing_done_rt(events);
  EXPECT_EQ(m.mode(), Mode::Recovering);
  events.clear_rt();
  m.recovery_done_rt(events);
  EXPECT_EQ(m.mode(), Mode::Idle);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].code, FaultCode::Workspace);
  EXPECT_FALSE(events[0].active) << "the EE is back inside the box";
  EXPECT_EQ(events[0].mode_before, Mode::Recovering);
  m.recovery_done_rt(events);  // ignored outside RECOVERING
  EXPECT_EQ(m.mode(), Mode::Idle);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 4, true, events), CommandResult::Accepted);
}

// The machine judges the present state only (the controller's ResetCheck): a second latched
// cause whose condition has gone (the arm fell too fast after the FAULT, then stopped) does not
// keep the robot in FAULT. Which causes are reset without a person is the host's fault policy.
TEST_F(ModeMachineTest, RecoveryStartsOnceEveryLatchedCauseHasGone) {
  start(3);
  Event cause;
  cause.code = FaultCode::Workspace;
  m.fault_rt(cause, events);
  cause.code = FaultCode::VelocityLimit;
  m.fault_rt(cause, events);
  EXPECT_EQ(m.fault_bits(), fault_bit(FaultCode::Workspace) | fault_bit(FaultCode::VelocityLimit));
  EXPECT_EQ(m.command_rt(Verb::ResetFault, 0, ResetCheck::Outside, events),
            CommandResult::RefusedOutsideLimits)
      << "still too fast";
  EXPECT_EQ(m.mode(), Mode::Fault);
  EXPECT_EQ(m.command_rt(Verb::ResetFault, 0, ResetCheck::WorkspaceOnly, events),
            CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Recovering);
  EXPECT_EQ(m.fault_bits(), 0U);
}

TEST_F(ModeMachineTest, AnyFaultDuringRecoveryLatchesFaultAgain) {
  start(3);
  Event cause;
  cause.code = FaultCode::Workspace;
  m.fault_rt(cause, events);
  ASSERT_EQ(m.command_rt(Verb::ResetFault, 0, ResetCheck::WorkspaceOnly, events),
            CommandResult::Accepted);
  cause.code = FaultCode::ReplyTimeout;
  m.fault_rt(cause, events);
  EXPECT_EQ(m.mode(), Mode::Fault);
  EXPECT_EQ(events[events.size() - 1].mode_before, Mode::Recovering);
  m.recovery_done_rt(events);
  EXPECT_EQ(m.mode(), Mode::Fault) << "latched: only reset_fault leaves FAULT";
}

TEST_F(ModeMachineTest, HoldCommandStopsARunningSession) {
  start(2);
  EXPECT_EQ(m.command_rt(Verb::Hold, 2, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Hold);
  EXPECT_EQ(m.command_rt(Verb::Hold, 2, true, events), CommandResult::Accepted);  // idempotent
}

// An operator's HOLD latches until their resume: a late host's HOLD does not latch, a commanded
// one does, through the SAFE_IDLE it decays into and through a FAULT and its reset; no session
// starts meanwhile, and the resume releases it wherever the session has gone.
TEST_F(ModeMachineTest, ACommandedHoldLatchesUntilAResumeEvenPastItsSession) {
  start(2);
  m.action_age_rt(ActionAge::Stale, events);
  ASSERT_EQ(m.mode(), Mode::Hold);
  EXPECT_FALSE(m.held_by_command()) << "a late host's HOLD is the host's to resume";
  ASSERT_EQ(m.command_rt(Verb::Hold, 2, true, events), CommandResult::Accepted);
  EXPECT_TRUE(m.held_by_command());
  m.action_age_rt(ActionAge::Lost, events);
  ASSERT_EQ(m.mode(), Mode::SafeIdle);
  EXPECT_TRUE(m.held_by_command());
  EXPECT_EQ(m.command_rt(Verb::StartSession, 3, true, events), CommandResult::RefusedMode);
  Event cause;
  cause.code = FaultCode::ReplyTimeout;
  m.fault_rt(cause, events);
  ASSERT_EQ(m.command_rt(Verb::ResetFault, 0, true, events), CommandResult::Accepted);
  ASSERT_EQ(m.mode(), Mode::Idle);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 3, true, events), CommandResult::RefusedMode)
      << "a FAULT and its reset do not release an operator's hold";
  EXPECT_EQ(m.command_rt(Verb::Resume, 0, true, events), CommandResult::Accepted);
  EXPECT_FALSE(m.held_by_command());
  EXPECT_EQ(m.mode(), Mode::Idle);
  EXPECT_EQ(m.command_rt(Verb::StartSession, 3, true, events), CommandResult::Accepted);

  // The operator's tool sends session 0: held and released in HOLD itself, RUNNING again in
  // the same session. A resume of another session releases nothing.
  ASSERT_EQ(m.command_rt(Verb::Hold, 0, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.command_rt(Verb::Resume, 9, true, events), CommandResult::RefusedSession);
  EXPECT_TRUE(m.held_by_command());
  ASSERT_EQ(m.command_rt(Verb::Resume, 0, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.mode(), Mode::Running);
  EXPECT_EQ(m.session_id(), 3);
  EXPECT_FALSE(m.held_by_command());
  // Not latched, an operator's resume (session 0) does not end the host's HOLD.
  m.action_age_rt(ActionAge::Stale, events);
  EXPECT_EQ(m.command_rt(Verb::Resume, 0, true, events), CommandResult::RefusedSession);
}

TEST_F(ModeMachineTest, ShutdownIsRefusedWhileRunningAndRequestedOtherwiseWithoutChangingMode) {
  start(2);
  EXPECT_EQ(m.command_rt(Verb::Shutdown, 2, true, events), CommandResult::RefusedMode);
  EXPECT_FALSE(m.shutdown_requested());
  EXPECT_EQ(m.mode(), Mode::Running);
  ASSERT_EQ(m.command_rt(Verb::Hold, 2, true, events), CommandResult::Accepted);
  EXPECT_EQ(m.command_rt(Verb::Shutdown, 0, true, events), CommandResult::Accepted);
  EXPECT_TRUE(m.shutdown_requested());
  EXPECT_EQ(m.mode(), Mode::Hold);
}

TEST_F(ModeMachineTest, UnknownVerbsAreRefused) {
  start(2);
  EXPECT_EQ(m.command_rt(static_cast<Verb>(42), 2, true, events),
            CommandResult::RefusedUnknownVerb);
  EXPECT_EQ(m.mode(), Mode::Running);
}

}  // namespace
}  // namespace mtrf::safety
