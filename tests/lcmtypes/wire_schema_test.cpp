#include "mtrf/msg/wire_schema.hpp"

#include <gtest/gtest.h>

#include "message_factory.hpp"
#include "mtrf/msg/messages.hpp"

namespace mtrf::msg {
namespace {

using testing::encode;

TEST(WireSchema, FingerprintsAreTheGeneratedHashes) {
  EXPECT_EQ(schema_of<action_t>().fingerprint, action_t::getHash());
  EXPECT_EQ(schema_of<training_stats_t>().fingerprint, training_stats_t::getHash());
}

TEST(WireSchema, ReportsTheFieldThatIsTruncated) {
  auto m = make_mocap(0);
  auto bytes = encode(m);
  bytes.pop_back();
  bytes.pop_back();
  const std::string why = wire::walk(schema_of<mocap_t>(), bytes.data(), bytes.size());
  EXPECT_NE(why.find("mocap_t.quat: truncated"), std::string::npos) << why;
}

TEST(WireSchema, RefusesArraysAboveTheLimit) {
  Layout big;
  big.n_joints = kMaxArrayLength + 1;
  auto bytes = encode(make_joint_state(big));
  const std::string why = wire::walk(schema_of<joint_state_t>(), bytes.data(), bytes.size());
  EXPECT_NE(why.find("joint_state_t.q: size 1025 outside [0, 1024]"), std::string::npos) << why;
}

TEST(WireSchema, RefusesMessagesAboveTheByteLimit) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(kMaxMessageBytes) + 1, 0);
  const std::string why = wire::walk(schema_of<mocap_t>(), bytes.data(), bytes.size());
  EXPECT_NE(why.find("larger than the limit"), std::string::npos) << why;
}

TEST(WireSchema, RefusesStringsWithEmbeddedNul) {
  auto ev = make_safety_event(1, -1);
  ev.detail = "ab";
  auto bytes = encode(ev);
  bytes[bytes.size() - 3] = 0;  // "a\0\0"
  const std::string why = wire::walk(schema_of<safety_event_t>(), bytes.data(), bytes.size());
  EXPECT_NE(why.find("string contains NUL"), std::string::npos) << why;
}

}  // namespace
}  // namespace mtrf::msg
