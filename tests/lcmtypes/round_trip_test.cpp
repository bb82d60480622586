// Every message type survives encode -> decode_and_validate -> encode bit-identically, for random
// values and random array sizes. This also proves each hand-written wire schema matches lcm-gen's
// encoder: decode() walks the schema first and refuses any byte count it does not expect.

#include <gtest/gtest.h>

#include "message_factory.hpp"
#include "mtrf/msg/receive.hpp"

namespace mtrf::msg {
namespace {

using testing::dhand_layout;
using testing::encode;
using testing::Factory;

template <class Msg>
void expect_round_trip(const Msg& sent, const Layout& layout) {
  ASSERT_TRUE(validate(sent, layout)) << validate(sent, layout).reason();
  const std::vector<uint8_t> bytes = encode(sent);
  ASSERT_FALSE(bytes.empty());
  Msg received;
  const Verdict v = decode_and_validate(bytes.data(), bytes.size(), layout, received);
  ASSERT_TRUE(v) << v.reason();
  EXPECT_EQ(encode(received), bytes) << Msg::getTypeName();
}

Layout random_layout(Factory& f) {
  Layout l;
  l.n_joints = static_cast<int32_t>(f.integer(1, 64));
  l.n_hand_joints = static_cast<int32_t>(f.integer(0, l.n_joints));
  l.n_action_groups = static_cast<int32_t>(f.integer(1, 8));
  l.joint_names_hash = f.integer(INT64_MIN, INT64_MAX);
  for (int64_t b = 0, n = f.integer(0, 6); b < n; ++b) l.bus_names.push_back(f.word());
  l.sim_nq = static_cast<int32_t>(f.integer(1, 100));
  l.sim_nv = static_cast<int32_t>(f.integer(1, 100));
  return l;
}

TEST(RoundTrip, EveryTypeIsBitIdenticalForTheRobotLayout) {
  Factory f(1);
  const Layout l = dhand_layout();
  for (int i = 0; i < 50; ++i) {
    expect_round_trip(f.joint_state(l), l);
    expect_round_trip(f.observation(l), l);
    expect_round_trip(f.action(l), l);
    expect_round_trip(f.command(), l);
    expect_round_trip(f.controller_status(l), l);
    expect_round_trip(f.safety_event(l), l);
    expect_round_trip(f.mocap(), l);
    expect_round_trip(f.sim_command(l), l);
    expect_round_trip(f.training_stats(), l);
  }
}

TEST(RoundTrip, EveryTypeIsBitIdenticalForRandomArraySizes) {
  Factory f(2);
  for (int i = 0; i < 200; ++i) {
    const Layout l = random_layout(f);
    expect_round_trip(f.joint_state(l), l);
    expect_round_trip(f.observation(l), l);
    expect_round_trip(f.action(l), l);
    expect_round_trip(f.controller_status(l), l);
    expect_round_trip(f.safety_event(l), l);
    expect_round_trip(f.sim_command(l), l);
    expect_round_trip(f.training_stats(), l);
  }
}

TEST(RoundTrip, ConstructedMessagesAreValidAsBuilt) {
  const Layout l = dhand_layout();
  auto obs = make_observation(l);
  EXPECT_TRUE(validate(obs, l)) << validate(obs, l).reason();
  EXPECT_EQ(obs.q.size(), 23U);
  auto action = make_action(l);
  action.session_id = 1;
  EXPECT_TRUE(validate(action, l)) << validate(action, l).reason();
  EXPECT_EQ(action.hand_q_target.size(), 16U);
  EXPECT_EQ(action.enable_mask, 0b11111);
  auto status = make_controller_status(l);
  EXPECT_TRUE(validate(status, l)) << validate(status, l).reason();
  EXPECT_EQ(status.bus_name, l.bus_names);
  auto state = make_joint_state(l);
  EXPECT_TRUE(validate(state, l)) << validate(state, l).reason();
  auto stats = make_training_stats({"recenter", "lift"});
  EXPECT_TRUE(validate(stats, l)) << validate(stats, l).reason();
}

}  // namespace
}  // namespace mtrf::msg
