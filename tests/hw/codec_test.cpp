// Specifies hw/src/codec.cpp: fixed-point round trip, saturation, frame assembly and rejection.
#include "mtrf/hw/codec.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/hw/reference_layout.hpp"

namespace mtrf::hw {
namespace {

using protocol::ScaleClass;
using protocol::WireScale;

constexpr ScaleClass kAllClasses[] = {ScaleClass::kArm80Nm, ScaleClass::kArm40Nm,
                                      ScaleClass::kArm9Nm, ScaleClass::kFinger};

// One LSB of a signed n-bit field over [-max, max], of an unsigned one over [0, max].
double signed_lsb(double max, unsigned bits) {
  return max / ((1 << (bits - 1)) - 1);
}
double unsigned_lsb(double max, unsigned bits) {
  return max / ((1 << bits) - 1);
}

void expect_command_round_trip(const JointCommand& c, const WireScale& s) {
  unsigned sat = 0, oor = 0;
  const JointCommand d = unpack_command_rt(pack_command_rt(c, s, sat), s, oor);
  EXPECT_EQ(sat, 0u);
  EXPECT_EQ(oor, 0u);
  EXPECT_LE(std::abs(d.position_rad - c.position_rad), signed_lsb(s.position_max_rad, 16));
  EXPECT_LE(std::abs(d.velocity_rad_s - c.velocity_rad_s), signed_lsb(s.velocity_max_rad_s, 12));
  EXPECT_LE(std::abs(d.kp_Nm_per_rad - c.kp_Nm_per_rad), unsigned_lsb(s.kp_max_Nm_per_rad, 12));
  EXPECT_LE(std::abs(d.kd_Nm_s_per_rad - c.kd_Nm_s_per_rad),
            unsigned_lsb(s.kd_max_Nm_s_per_rad, 12));
  EXPECT_LE(std::abs(d.torque_ff_Nm - c.torque_ff_Nm), signed_lsb(s.torque_max_Nm, 12));
}

TEST(Codec, CommandRoundTripWithinOneLsbAtRangeLimitsAndZero) {
  for (ScaleClass k : kAllClasses) {
    const WireScale s = protocol::wire_scale(k);
    expect_command_round_trip({0, 0, 0, 0, 0}, s);
    expect_command_round_trip({s.position_max_rad, s.velocity_max_rad_s, s.kp_max_Nm_per_rad,
                               s.kd_max_Nm_s_per_rad, s.torque_max_Nm},
                              s);
    expect_command_round_trip({-s.position_max_rad, -s.velocity_max_rad_s, 0, 0, -s.torque_max_Nm},
                              s);
  }
}

TEST(Codec, ZeroIsExactOnTheWire) {
  const WireScale s = protocol::wire_scale(ScaleClass::kArm80Nm);
  unsigned sat = 0, oor = 0;
  const JointCommand d = unpack_command_rt(pack_command_rt({}, s, sat), s, oor);
  EXPECT_EQ(d.position_rad, 0.0);
  EXPECT_EQ(d.velocity_rad_s, 0.0);
  EXPECT_EQ(d.torque_ff_Nm, 0.0);
}

TEST(Codec, CommandRoundTripWithinOneLsbForRandomValues) {
  std::mt19937_64 rng(42);
  for (ScaleClass k : kAllClasses) {
    const WireScale s = protocol::wire_scale(k);
    std::uniform_real_distribution<double> u(-1.0, 1.0), p(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
      expect_command_round_trip(
          {u(rng) * s.position_max_rad, u(rng) * s.velocity_max_rad_s, p(rng) * s.kp_max_Nm_per_rad,
           p(rng) * s.kd_max_Nm_s_per_rad, u(rng) * s.torque_max_Nm},
          s);
    }
  }
}

TEST(Codec, ReplyRoundTripWithinOneLsbForRandomValues) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), t(-40.0, 215.0);
  for (ScaleClass k : kAllClasses) {
    const WireScale s = protocol::wire_scale(k);
    for (int i = 0; i < 2000; ++i) {
      JointReply r{u(rng) * s.position_max_rad,
                   u(rng) * s.velocity_max_rad_s,
                   u(rng) * s.torque_max_Nm,
                   t(rng),
                   static_cast<std::uint8_t>(i & 0x7f),
                   static_cast<std::uint8_t>(i)};
      unsigned sat = 0;
      const JointReply d = unpack_reply_rt(pack_reply_rt(r, s, sat), s);
      EXPECT_EQ(sat, 0u);
      EXPECT_LE(std::abs(d.position_rad - r.position_rad), signed_lsb(s.position_max_rad, 16));
      EXPECT_LE(std::abs(d.velocity_rad_s - r.velocity_rad_s),
                signed_lsb(s.velocity_max_rad_s, 12));
      EXPECT_LE(std::abs(d.torque_Nm - r.torque_Nm), signed_lsb(s.torque_max_Nm, 12));
      EXPECT_LE(std::abs(d.temperature_C - r.temperature_C), 1.0);
      EXPECT_EQ(d.faults, r.faults);
      EXPECT_EQ(d.counter, r.counter);
    }
  }
}

TEST(Codec, OutOfRangeCommandSaturatesToRangeEndAndIsReported) {
  const WireScale s = protocol::wire_scale(ScaleClass::kFinger);
  unsigned sat = 0, oor = 0;
  const JointCommand c{100.0, -1e6, -5.0, 1e9, 3.0 * s.torque_max_Nm};
  const JointCommand d = unpack_command_rt(pack_command_rt(c, s, sat), s, oor);
  EXPECT_EQ(sat, 5u);
  EXPECT_NEAR(d.position_rad, s.position_max_rad, 1e-12);
  EXPECT_NEAR(d.velocity_rad_s, -s.velocity_max_rad_s, 1e-12);
  EXPECT_EQ(d.kp_Nm_per_rad, 0.0);
  EXPECT_NEAR(d.kd_Nm_s_per_rad, s.kd_max_Nm_s_per_rad, 1e-12);
  EXPECT_NEAR(d.torque_ff_Nm, s.torque_max_Nm, 1e-12);
}

TEST(Codec, ReservedCodeOnTheWireDecodesAsRangeEndAndIsCounted) {
  const WireScale s = protocol::wire_scale(ScaleClass::kArm9Nm);
  unsigned oor = 0;
  const std::uint64_t reserved_pos = 0x8000;  // -2^15 in the 16-bit position field
  const JointCommand d = unpack_command_rt(reserved_pos, s, oor);
  EXPECT_EQ(oor, 1u);
  EXPECT_NEAR(d.position_rad, -s.position_max_rad, 1e-12);
}

struct Fixture : ::testing::Test {
  Layout layout = reference_fd_layout();
  std::vector<JointCommand> cmd = std::vector<JointCommand>(layout.joint_count());
  std::vector<JointReply> rep = std::vector<JointReply>(layout.joint_count());
};

TEST_F(Fixture, GroupCommandFrameCarriesEveryJointOfTheGroup) {
  for (std::size_t j = 0; j < cmd.size(); ++j) cmd[j].position_rad = 0.01 * static_cast<double>(j);
  for (std::size_t b = 0; b < layout.buses.size(); ++b) {
    Frame f;
    ASSERT_EQ(encode_command_rt(layout, b, 0, cmd, f), EncodeStatus::kOk);
    EXPECT_TRUE(f.is_fd());
    EXPECT_EQ(f.can.flags & CANFD_BRS, CANFD_BRS);
    EXPECT_EQ(f.id(), protocol::kGroupCommandBase);
    EXPECT_EQ(f.can.len, 64);  // 7 or 8 slots of 8 bytes -> 64-byte FD frame
    std::vector<JointCommand> got(layout.joint_count());
    ASSERT_TRUE(decode_command_rt(layout, b, f, got).ok());
    for (std::uint16_t j : layout.buses[b].joints) {
      EXPECT_LE(std::abs(got[j].position_rad - cmd[j].position_rad),
                signed_lsb(layout.scale[j].position_max_rad, 16));
    }
  }
}

TEST_F(Fixture, NonFiniteCommandWritesNoFrame) {
  cmd[3].kp_Nm_per_rad = std::numeric_limits<double>::quiet_NaN();
  Frame f;
  f.can.len = 0;
  EXPECT_EQ(encode_command_rt(layout, 0, 0, cmd, f), EncodeStatus::kNonFinite);
  EXPECT_EQ(f.can.len, 0);
  cmd[3].kp_Nm_per_rad = 0;
  cmd[4].torque_ff_Nm = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_command_rt(layout, 0, 0, cmd, f), EncodeStatus::kNonFinite);
}

TEST_F(Fixture, SaturatedCommandIsSentAndReported) {
  cmd[0].torque_ff_Nm = 1e4;
  Frame f;
  EXPECT_EQ(encode_command_rt(layout, 0, 0, cmd, f), EncodeStatus::kSaturated);
  EXPECT_EQ(f.can.len, 64);
}

TEST_F(Fixture, BadGroupIndexIsRejected) {
  Frame f;
  EXPECT_EQ(encode_command_rt(layout, 0, 5, cmd, f), EncodeStatus::kBadGroup);
  EXPECT_EQ(encode_command_rt(layout, 9, 0, cmd, f), EncodeStatus::kBadGroup);
}

Frame reply_frame(const Layout& layout, std::size_t bus, std::vector<JointReply>& rep,
                  std::uint8_t counter) {
  for (std::uint16_t j : layout.buses[bus].joints) rep[j].counter = counter;
  Frame f;
  EXPECT_EQ(encode_reply_rt(layout, bus, 0, rep, f), EncodeStatus::kOk);
  return f;
}

TEST_F(Fixture, ReplyDecodesWhenCounterAdvancesByOneIncludingWrap) {
  ReplyDecoder dec(layout, 1);
  for (int k = 0; k < 600; ++k) {  // wraps 255 -> 0 twice
    const Frame f = reply_frame(layout, 1, rep, static_cast<std::uint8_t>(k));
    std::vector<JointReply> out(layout.joint_count());
    const DecodeResult r = dec.decode_rt(f, out);
    ASSERT_EQ(r.status, DecodeStatus::kOk) << "cycle " << k;
    EXPECT_EQ(out[layout.buses[1].joints[0]].counter, static_cast<std::uint8_t>(k));
  }
}

TEST_F(Fixture, ReplyAfterLostRepliesIsAcceptedAndAStaleOneRejectedAndResynced) {
  ReplyDecoder dec(layout, 0);
  std::vector<JointReply> out(layout.joint_count());
  ASSERT_TRUE(dec.decode_rt(reply_frame(layout, 0, rep, 10), out).ok());
  rep[0].position_rad = 0.5;
  // 11 was lost on the wire: 12 is still this cycle's fresh reply.
  ASSERT_TRUE(dec.decode_rt(reply_frame(layout, 0, rep, 12), out).ok());
  EXPECT_NEAR(out[0].position_rad, 0.5, 1e-3);
  EXPECT_EQ(dec.decode_rt(reply_frame(layout, 0, rep, 250), out).status, DecodeStatus::kCounterJump)
      << "a jump far past the window is refused";
  ASSERT_TRUE(dec.decode_rt(reply_frame(layout, 0, rep, 251), out).ok()) << "resynced";
  // kMaxCounterStep - 1 lost in a row, across the wrap: still accepted.
  const auto far = static_cast<std::uint8_t>(251 + protocol::kMaxCounterStep);
  ASSERT_TRUE(dec.decode_rt(reply_frame(layout, 0, rep, far), out).ok());
  // A repeat (duplicated frame) and a step back (a stale frame) are refused, naming both counters,
  // and write nothing.
  rep[0].position_rad = 1.0;
  const DecodeResult repeat = dec.decode_rt(reply_frame(layout, 0, rep, far), out);
  EXPECT_EQ(repeat.status, DecodeStatus::kCounterJump);
  EXPECT_EQ(repeat.expected, static_cast<std::uint8_t>(far + 1));
  EXPECT_EQ(repeat.actual, far);
  EXPECT_NEAR(out[0].position_rad, 0.5, 1e-3) << "nothing written on rejection";
  EXPECT_EQ(
      dec.decode_rt(reply_frame(layout, 0, rep, static_cast<std::uint8_t>(far - 1)), out).status,
      DecodeStatus::kCounterJump);
  EXPECT_EQ(
      dec.decode_rt(reply_frame(layout, 0, rep, static_cast<std::uint8_t>(far + 9)), out).status,
      DecodeStatus::kCounterJump)
      << "resynced to the step back: +10 is past the window";
  EXPECT_TRUE(
      dec.decode_rt(reply_frame(layout, 0, rep, static_cast<std::uint8_t>(far + 10)), out).ok());
}

TEST_F(Fixture, ReplyWithWrongLengthIsRejectedWithBothLengths) {
  ReplyDecoder dec(layout, 0);
  Frame f = reply_frame(layout, 0, rep, 0);
  f.can.len = 48;
  const DecodeResult r = dec.decode_rt(f, rep);
  EXPECT_EQ(r.status, DecodeStatus::kWrongLength);
  EXPECT_EQ(r.expected, 64);
  EXPECT_EQ(r.actual, 48);
}

TEST_F(Fixture, ReplyWithUnknownIdIsRejected) {
  ReplyDecoder dec(layout, 0);
  Frame f = reply_frame(layout, 0, rep, 0);
  f.can.can_id = protocol::kGroupReplyBase + 3;  // group 3 does not exist on "arm"
  EXPECT_EQ(dec.decode_rt(f, rep).status, DecodeStatus::kUnknownId);
  f.can.can_id = protocol::kGroupCommandBase;  // a command id is not a reply
  EXPECT_EQ(dec.decode_rt(f, rep).status, DecodeStatus::kUnknownId);
}

TEST_F(Fixture, ClassicFrameWhereFdExpectedIsWrongFormat) {
  ReplyDecoder dec(layout, 0);
  Frame f = reply_frame(layout, 0, rep, 0);
  f.can.flags = 0;
  EXPECT_EQ(dec.decode_rt(f, rep).status, DecodeStatus::kWrongFormat);
  f = reply_frame(layout, 0, rep, 1);
  f.can.can_id |= CAN_ERR_FLAG;
  EXPECT_EQ(dec.decode_rt(f, rep).status, DecodeStatus::kWrongFormat);
}

TEST(CodecClassic, ClassicLayoutSendsOneJointPerEightByteFrame) {
  const Layout layout = reference_single_classic_layout();
  ASSERT_EQ(layout.joint_count(), 23u);
  std::vector<JointCommand> cmd(23);
  cmd[22].position_rad = -0.5;
  const BusLayout& bus = layout.buses[0];
  ASSERT_EQ(bus.groups.size(), 23u);
  Frame f;
  ASSERT_EQ(encode_command_rt(layout, 0, 22, cmd, f), EncodeStatus::kOk);
  EXPECT_FALSE(f.is_fd());
  EXPECT_EQ(f.can.len, 8);
  EXPECT_EQ(f.id(), protocol::kNodeCommandBase + layout.joints[22].node_id);
  std::vector<JointCommand> got(layout.joint_count());
  ASSERT_TRUE(decode_command_rt(layout, 0, f, got).ok());
  EXPECT_NEAR(got[22].position_rad, -0.5, signed_lsb(layout.scale[22].position_max_rad, 16));
}

// The worked example of docs/can_protocol.md §9: node 3, class arm_40Nm, classic mode.
TEST(CodecClassic, DocumentedExampleBytesMatchTheProtocolDocument) {
  const WireScale s = protocol::wire_scale(ScaleClass::kArm40Nm);
  unsigned sat = 0;
  EXPECT_EQ(pack_command_rt({0.5, -0.25, 100.0, 2.0, 1.5}, s, sat), 0x03D0A419AFC0051FULL);
  JointReply r{0.5, -0.25, 1.2, 41.0, 0, 0x2A};
  EXPECT_EQ(pack_reply_rt(r, s, sat), 0x2A0051031FC0051FULL);
  EXPECT_EQ(sat, 0u);
}

TEST(CodecManagement, ManagementFramesRoundTripAndBadCheckByteIsMalformed) {
  Frame f;
  encode_management_rt(5, protocol::Verb::kSetZero, f);
  EXPECT_EQ(f.id(), 5u);
  EXPECT_EQ(f.can.len, 8);
  std::uint8_t node = 0;
  protocol::Verb verb{};
  ASSERT_TRUE(decode_management_rt(f, node, verb).ok());
  EXPECT_EQ(node, 5);
  EXPECT_EQ(verb, protocol::Verb::kSetZero);
  f.can.data[1] ^= 0x01;
  EXPECT_EQ(decode_management_rt(f, node, verb).status, DecodeStatus::kMalformed);
  encode_management_rt(protocol::kBroadcastNode, protocol::Verb::kDisable, f);
  ASSERT_TRUE(decode_management_rt(f, node, verb).ok());
  EXPECT_EQ(node, 0);

  encode_management_ack_rt(9, protocol::Verb::kSetZero, protocol::AckStatus::kRejectedWhileEnabled,
                           protocol::fault::kDisabled, f);
  protocol::AckStatus st{};
  std::uint8_t faults = 0;
  ASSERT_TRUE(decode_management_ack_rt(f, node, verb, st, faults).ok());
  EXPECT_EQ(node, 9);
  EXPECT_EQ(st, protocol::AckStatus::kRejectedWhileEnabled);
  EXPECT_EQ(faults, protocol::fault::kDisabled);
  f.can.len = 4;
  EXPECT_EQ(decode_management_ack_rt(f, node, verb, st, faults).status, DecodeStatus::kWrongLength);
}

TEST(CodecStrings, EveryStatusHasAReason) {
  EXPECT_STRNE(to_string(DecodeStatus::kCounterJump), "unknown");
  EXPECT_STRNE(to_string(DecodeStatus::kWrongLength), "unknown");
  EXPECT_STRNE(to_string(EncodeStatus::kNonFinite), "unknown");
}

}  // namespace
}  // namespace mtrf::hw
