#include "mtrf/rt_controller/inbound.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "mtrf/msg/messages.hpp"

namespace mtrf::rt {
namespace {

msg::Layout layout() {
  msg::Layout l;
  l.n_joints = 23;
  l.n_hand_joints = 16;
  l.n_action_groups = 5;
  l.bus_names = {"arm", "fingers12", "fingers34"};
  return l;
}

const msg::AuthKey kKey = msg::AuthKey::from_bytes(std::string(32, 'x'));

template <class Msg>
std::vector<uint8_t> bytes_of(const Msg& m) {
  std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

action_t signed_action(int64_t session, int64_t seq) {
  action_t a = msg::make_action(layout());
  a.session_id = session;
  a.seq = seq;
  msg::sign(a, kKey);
  return a;
}

TEST(ActionGate, AcceptsSignedActionsOfTheRunningSessionInOrder) {
  ActionGate gate(layout(), kKey);
  action_t out;
  for (int64_t seq = 0; seq < 5; ++seq) {
    const auto b = bytes_of(signed_action(3, seq));
    EXPECT_TRUE(gate.accept(b.data(), b.size(), 3, out)) << gate.refusals().last_reason;
    EXPECT_EQ(out.seq, seq);
  }
  EXPECT_EQ(gate.refusals().total, 0);
}

TEST(ActionGate, RefusesReplayedAndReorderedActions) {
  ActionGate gate(layout(), kKey);
  action_t out;
  const auto first = bytes_of(signed_action(3, 10));
  ASSERT_TRUE(gate.accept(first.data(), first.size(), 3, out));
  EXPECT_FALSE(gate.accept(first.data(), first.size(), 3, out)) << "exact replay";
  const auto older = bytes_of(signed_action(3, 9));
  EXPECT_FALSE(gate.accept(older.data(), older.size(), 3, out)) << "reordered";
  EXPECT_EQ(gate.refusals().by_reason[static_cast<int>(Refusal::Replayed)], 2);
  EXPECT_NE(gate.refusals().last_reason.find("seq 9 <= last 10"), std::string::npos);
}

TEST(ActionGate, RefusesOtherSessionsAndActionsWithoutASession) {
  ActionGate gate(layout(), kKey);
  action_t out;
  const auto b = bytes_of(signed_action(2, 0));
  EXPECT_FALSE(gate.accept(b.data(), b.size(), 3, out));
  EXPECT_FALSE(gate.accept(b.data(), b.size(), 0, out));
  EXPECT_EQ(gate.refusals().by_reason[static_cast<int>(Refusal::WrongSession)], 1);
  EXPECT_EQ(gate.refusals().by_reason[static_cast<int>(Refusal::NoSession)], 1);
}

TEST(ActionGate, ANewSessionStartsANewSequence) {
  ActionGate gate(layout(), kKey);
  action_t out;
  const auto a = bytes_of(signed_action(3, 50));
  ASSERT_TRUE(gate.accept(a.data(), a.size(), 3, out));
  const auto b = bytes_of(signed_action(4, 0));
  EXPECT_TRUE(gate.accept(b.data(), b.size(), 4, out)) << gate.refusals().last_reason;
}

TEST(ActionGate, RefusesUntaggedTamperedAndMalformedActions) {
  ActionGate gate(layout(), kKey);
  action_t out;
  action_t untagged = msg::make_action(layout());
  untagged.session_id = 3;
  auto b = bytes_of(untagged);
  EXPECT_FALSE(gate.accept(b.data(), b.size(), 3, out));
  action_t tampered = signed_action(3, 1);
  tampered.hand_q_target[0] = 1.0;
  b = bytes_of(tampered);
  EXPECT_FALSE(gate.accept(b.data(), b.size(), 3, out));
  EXPECT_EQ(gate.refusals().by_reason[static_cast<int>(Refusal::BadAuth)], 2);
  action_t nan = signed_action(3, 2);
  nan.ee_pos_target[0] = std::numeric_limits<double>::quiet_NaN();
  msg::sign(nan, kKey);
  b = bytes_of(nan);
  EXPECT_FALSE(gate.accept(b.data(), b.size(), 3, out));
  b.resize(b.size() / 2);
  EXPECT_FALSE(gate.accept(b.data(), b.size(), 3, out));
  EXPECT_EQ(gate.refusals().by_reason[static_cast<int>(Refusal::Malformed)], 2);
  EXPECT_NE(gate.refusals().last_reason.find("malformed: action_t"), std::string::npos)
      << gate.refusals().last_reason;
}

TEST(ActionGate, AcceptsUntaggedActionsOnlyWhenAuthenticationIsExplicitlyOff) {
  ActionGate gate(layout(), msg::AuthKey::disabled());
  action_t a = msg::make_action(layout());
  a.session_id = 1;
  const auto b = bytes_of(a);
  action_t out;
  EXPECT_TRUE(gate.accept(b.data(), b.size(), 1, out));
}

command_t signed_command(int8_t verb, int64_t session, int64_t seq) {
  command_t c = msg::make_command(verb, session);
  c.seq = seq;
  msg::sign(c, kKey);
  return c;
}

TEST(CommandGate, RefusesReplayedCommandsPerSession) {
  CommandGate gate(layout(), kKey);
  command_t out;
  const auto start = bytes_of(signed_command(command_t::VERB_START_SESSION, 5, 0));
  EXPECT_TRUE(gate.accept(start.data(), start.size(), out));
  EXPECT_FALSE(gate.accept(start.data(), start.size(), out)) << "replayed start_session";
  const auto hold = bytes_of(signed_command(command_t::VERB_HOLD, 5, 1));
  EXPECT_TRUE(gate.accept(hold.data(), hold.size(), out));
  const auto estop = bytes_of(signed_command(command_t::VERB_ESTOP, 0, 0));
  EXPECT_TRUE(gate.accept(estop.data(), estop.size(), out)) << "operator stream is separate";
  const auto old = bytes_of(signed_command(command_t::VERB_RESUME, 4, 9));
  EXPECT_FALSE(gate.accept(old.data(), old.size(), out)) << "an older session cannot come back";
  EXPECT_EQ(gate.refusals().total, 2);
}

TEST(CommandGate, RefusesUnknownVerbsAndBadTags) {
  CommandGate gate(layout(), kKey);
  command_t out;
  command_t bad = signed_command(command_t::VERB_HOLD, 1, 0);
  bad.verb = 42;
  msg::sign(bad, kKey);
  auto b = bytes_of(bad);
  EXPECT_FALSE(gate.accept(b.data(), b.size(), out));
  EXPECT_NE(gate.refusals().last_reason.find("command_t.verb = 42: unknown verb"),
            std::string::npos);
  command_t forged = signed_command(command_t::VERB_ESTOP, 0, 0);
  msg::sign(forged, msg::AuthKey::from_bytes(std::string(32, 'y')));
  b = bytes_of(forged);
  EXPECT_FALSE(gate.accept(b.data(), b.size(), out));
  EXPECT_EQ(gate.refusals().by_reason[static_cast<int>(Refusal::BadAuth)], 1);
}

}  // namespace
}  // namespace mtrf::rt
