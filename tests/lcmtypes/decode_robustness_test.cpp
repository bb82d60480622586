// Decoding hostile bytes never crashes, never reads out of bounds (run under ASan/UBSan with
// -DMTRF_SANITIZE=ON) and never allocates more than the limits allow: random byte strings,
// every truncation of a valid message, random bit flips, and forged size fields are all
// rejected with a reason.

#include <gtest/gtest.h>

#include "largest_allocation.hpp"
#include "message_factory.hpp"
#include "mtrf/msg/receive.hpp"

namespace mtrf::msg {
namespace {

using testing::dhand_layout;
using testing::encode;
using testing::Factory;

// Feeds `bytes` to the receive path of every type; each must reject or accept without crashing.
// Returns how many types accepted.
int feed_all(const std::vector<uint8_t>& bytes, const Layout& l) {
  int accepted = 0;
  joint_state_t a;
  observation_t b;
  action_t c;
  command_t d;
  controller_status_t e;
  safety_event_t f;
  mocap_t g;
  sim_command_t h;
  training_stats_t i;
  const void* p = bytes.data();
  const std::size_t n = bytes.size();
  accepted += decode_and_validate(p, n, l, a).ok();
  accepted += decode_and_validate(p, n, l, b).ok();
  accepted += decode_and_validate(p, n, l, c).ok();
  accepted += decode_and_validate(p, n, l, d).ok();
  accepted += decode_and_validate(p, n, l, e).ok();
  accepted += decode_and_validate(p, n, l, f).ok();
  accepted += decode_and_validate(p, n, l, g).ok();
  accepted += decode_and_validate(p, n, l, h).ok();
  accepted += decode_and_validate(p, n, l, i).ok();
  return accepted;
}

std::vector<std::vector<uint8_t>> valid_samples(Factory& f, const Layout& l) {
  return {encode(f.joint_state(l)), encode(f.observation(l)),       encode(f.action(l)),
          encode(f.command()),      encode(f.controller_status(l)), encode(f.safety_event(l)),
          encode(f.mocap()),        encode(f.sim_command(l)),       encode(f.training_stats())};
}

TEST(DecodeRobustness, RandomBytesAreRejected) {
  Factory f(3);
  const Layout l = dhand_layout();
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    std::vector<uint8_t> bytes(static_cast<std::size_t>(f.integer(0, 2048)));
    for (auto& b : bytes) b = static_cast<uint8_t>(f.integer(0, 255));
    accepted += feed_all(bytes, l);
  }
  EXPECT_EQ(accepted, 0);  // a random 8-byte fingerprint matches with probability 2^-64
}

TEST(DecodeRobustness, RandomBytesBehindAValidFingerprintAreRejectedOrValid) {
  Factory f(4);
  const Layout l = dhand_layout();
  for (const auto& sample : valid_samples(f, l)) {
    for (int i = 0; i < 300; ++i) {
      std::vector<uint8_t> bytes(sample.begin(), sample.begin() + 8);  // right fingerprint
      bytes.resize(8 + static_cast<std::size_t>(f.integer(0, 1500)));
      for (std::size_t k = 8; k < bytes.size(); ++k)
        bytes[k] = static_cast<uint8_t>(f.integer(0, 255));
      feed_all(bytes, l);  // must not crash; acceptance is possible only for valid contents
    }
  }
}

TEST(DecodeRobustness, EveryTruncationOfAValidMessageIsRejected) {
  Factory f(5);
  const Layout l = dhand_layout();
  for (const auto& sample : valid_samples(f, l)) {
    ASSERT_EQ(feed_all(sample, l), 1);
    for (std::size_t len = 0; len < sample.size(); ++len) {
      const std::vector<uint8_t> cut(sample.begin(),
                                     sample.begin() + static_cast<std::ptrdiff_t>(len));
      EXPECT_EQ(feed_all(cut, l), 0) << "truncated to " << len << " of " << sample.size();
    }
    std::vector<uint8_t> longer = sample;
    longer.push_back(0);
    EXPECT_EQ(feed_all(longer, l), 0) << "one trailing byte";
  }
}

TEST(DecodeRobustness, BitFlipsNeverCrash) {
  Factory f(6);
  const Layout l = dhand_layout();
  for (const auto& sample : valid_samples(f, l)) {
    for (int i = 0; i < 2000; ++i) {
      std::vector<uint8_t> bytes = sample;
      for (int64_t k = 0, flips = f.integer(1, 4); k < flips; ++k) {
        const auto at =
            static_cast<std::size_t>(f.integer(0, static_cast<int64_t>(bytes.size()) - 1));
        bytes[at] ^= static_cast<uint8_t>(1U << f.integer(0, 7));
      }
      EXPECT_LE(feed_all(bytes, l), 1);
    }
  }
}

// Overwrites the big-endian int32 at `offset`.
void put_i32(std::vector<uint8_t>& bytes, std::size_t offset, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int k = 0; k < 4; ++k)
    bytes[offset + static_cast<std::size_t>(k)] = static_cast<uint8_t>(u >> (24 - 8 * k));
}

TEST(DecodeRobustness, ForgedSizeFieldsAreRefusedBeforeAllocating) {
  Factory f(7);
  const Layout l = dhand_layout();
  const auto state = encode(f.joint_state(l));
  // joint_state_t: fingerprint 8, utime 8, seq 8, mode 1, hash 8 -> n_joints at offset 33.
  constexpr std::size_t kNJointsOffset = 33;
  for (int32_t forged : {-1, -2147483647 - 1, 2147483647, 1 << 29, 1 << 28, 1025, 24, 22}) {
    std::vector<uint8_t> bytes = state;
    put_i32(bytes, kNJointsOffset, forged);
    joint_state_t out;
    testing::start_tracking_allocations();
    const Verdict v = decode_and_validate(bytes.data(), bytes.size(), l, out);
    const std::size_t largest_bytes = testing::stop_tracking_allocations();
    EXPECT_FALSE(v) << "n_joints forged to " << forged;
    EXPECT_LT(largest_bytes, std::size_t{1} << 16) << "n_joints forged to " << forged;
    EXPECT_NE(v.reason().find("joint_state_t"), std::string::npos) << v.reason();
  }
}

TEST(DecodeRobustness, ForgedStringLengthsAreRefused) {
  Factory f(8);
  const Layout l = dhand_layout();
  auto ev = f.safety_event(l);
  ev.detail = "x";
  auto bytes = encode(ev);
  // detail is the last field: int32 length (2) then "x\0".
  const std::size_t len_at = bytes.size() - 6;
  for (int32_t forged : {0, -1, -100, 3, 1 << 30}) {
    put_i32(bytes, len_at, forged);
    safety_event_t out;
    const Verdict v = decode_and_validate(bytes.data(), bytes.size(), l, out);
    EXPECT_FALSE(v) << "string length forged to " << forged;
  }
}

TEST(DecodeRobustness, AnotherTypesBytesAreRejectedByFingerprint) {
  Factory f(9);
  const Layout l = dhand_layout();
  const auto bytes = encode(f.mocap());
  action_t out;
  const Verdict v = decode_and_validate(bytes.data(), bytes.size(), l, out);
  ASSERT_FALSE(v);
  EXPECT_NE(v.reason().find("fingerprint"), std::string::npos) << v.reason();
}

}  // namespace
}  // namespace mtrf::msg
