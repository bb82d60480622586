// The virtual motor firmware against docs/can_protocol.md §6 and §8, driven through the real codec
// over a loopback bus, as the controller drives it.

#include "mtrf/sim_bridge/virtual_firmware.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "mtrf/hw/loopback_bus.hpp"
#include "mtrf/hw/reference_layout.hpp"

namespace mtrf::sim {
namespace {

namespace fault = hw::protocol::fault;

class VirtualFirmwareTest : public ::testing::Test {
 protected:
  VirtualFirmwareTest() : layout(hw::reference_fd_layout()), n(layout.joint_count()) {
    std::vector<hw::Bus*> sim_ends;
    for (std::size_t b = 0; b < layout.buses.size(); ++b) {
      auto [c, s] = hw::LoopbackBus::make_pair(256);
      ctrl.push_back(std::move(c));
      sim_ends.push_back(s.get());
      sims.push_back(std::move(s));
    }
    FirmwareConfig config;
    for (std::size_t j = 0; j < n; ++j) config.motors.push_back(MotorModel::for_joint(1.0, 80.0));
    fw = std::make_unique<VirtualFirmware>(layout, sim_ends, config);
    q.assign(n, 0.0);
    qd.assign(n, 0.0);
    tau.assign(n, 0.0);
  }
  void manage(hw::protocol::Verb verb) {
    hw::Frame f;
    hw::encode_management_rt(hw::protocol::kBroadcastNode, verb, f);
    for (auto& b : ctrl) b->send_rt(f);
  }
  void command(const hw::JointCommand& c) {
    std::vector<hw::JointCommand> all(n, c);
    hw::Frame f;
    for (std::size_t b = 0; b < layout.buses.size(); ++b) {
      for (std::size_t g = 0; g < layout.buses[b].groups.size(); ++g) {
        ASSERT_GE(static_cast<int>(hw::encode_command_rt(layout, b, g, all, f)), 0);
        ctrl[b]->send_rt(f);
      }
    }
  }
  hw::Layout layout;
  std::size_t n;
  std::vector<std::unique_ptr<hw::LoopbackBus>> ctrl, sims;
  std::unique_ptr<VirtualFirmware> fw;
  std::vector<double> q, qd, tau;
};

TEST_F(VirtualFirmwareTest, IsDisabledAndLimpAfterPowerUp) {
  command({0.5, 0, 10, 0, 0.3});
  fw->receive_rt(0.0);
  fw->torques_rt(q.data(), qd.data(), 0.0, tau.data());
  for (std::size_t j = 0; j < n; ++j) {
    EXPECT_EQ(tau[j], 0.0);
    EXPECT_NE(fw->fault_bits(static_cast<int>(j)) & fault::kDisabled, 0);
  }
}

TEST_F(VirtualFirmwareTest, AppliesTheImpedanceLawClampedToTheMotorLimit) {
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.0);
  command({0.1, 0.0, 2.0, 0.5, 0.05});
  fw->receive_rt(0.001);
  qd[9] = 0.2;
  fw->torques_rt(q.data(), qd.data(), 0.001, tau.data());
  // 2 (0.1 - 0) + 0.5 (0 - 0.2) + 0.05 = 0.15 N·m (finger wire scale: kp LSB 4.9 mN·m/rad).
  EXPECT_NEAR(tau[9], 0.15, 0.01);
  command({1.0, 0.0, 20.0, 0.0, 0.0});  // 20 N·m wanted, motor limit 1 N·m
  fw->receive_rt(0.002);
  fw->torques_rt(q.data(), qd.data(), 0.002, tau.data());
  EXPECT_DOUBLE_EQ(tau[9], 1.0);
}

TEST_F(VirtualFirmwareTest, GoesLimpAndLatchesTheTimeoutWithout25msOfCommands) {
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.0);
  command({0.0, 0.0, 0.0, 0.0, 0.5});
  fw->receive_rt(0.010);
  fw->torques_rt(q.data(), qd.data(), 0.034, tau.data());
  EXPECT_NEAR(tau[0], 0.5, 0.05) << "24 ms after the command: still driving (arm LSB 49 mN·m)";
  fw->torques_rt(q.data(), qd.data(), 0.0351, tau.data());
  EXPECT_DOUBLE_EQ(tau[0], 0.0) << "25 ms without a command: zero torque";
  EXPECT_NE(fw->fault_bits(0) & fault::kCommandTimeout, 0);
  command({0.0, 0.0, 0.0, 0.0, 0.5});  // a late command is answered but not applied
  fw->receive_rt(0.040);
  fw->torques_rt(q.data(), qd.data(), 0.040, tau.data());
  EXPECT_DOUBLE_EQ(tau[0], 0.0) << "latched until CLEAR_FAULTS / ENABLE";
  manage(hw::protocol::Verb::kClearFaults);
  command({0.0, 0.0, 0.0, 0.0, 0.5});
  fw->receive_rt(0.041);
  fw->torques_rt(q.data(), qd.data(), 0.041, tau.data());
  EXPECT_NEAR(tau[0], 0.5, 0.05);
}

// sim_bridge reports each latch from these stamps (docs/sim_bridge.md "Motor watchdog report").
TEST_F(VirtualFirmwareTest, StampsTheLastCommandAndTheLatchOfItsCommandTimeout) {
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.0);
  EXPECT_TRUE(std::isnan(fw->command_timeout_latched_s(0))) << "not latched";
  command({0.0, 0.0, 0.0, 0.0, 0.5});
  fw->receive_rt(0.010);
  EXPECT_DOUBLE_EQ(fw->last_command_s(0), 0.010);
  fw->torques_rt(q.data(), qd.data(), 0.0349, tau.data());
  EXPECT_TRUE(std::isnan(fw->command_timeout_latched_s(0))) << "24.9 ms: not yet";
  fw->torques_rt(q.data(), qd.data(), 0.0351, tau.data());
  EXPECT_DOUBLE_EQ(fw->command_timeout_latched_s(0), 0.0351);
  fw->torques_rt(q.data(), qd.data(), 0.040, tau.data());
  EXPECT_DOUBLE_EQ(fw->command_timeout_latched_s(0), 0.0351) << "the latch keeps its first stamp";
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.041);
  EXPECT_TRUE(std::isnan(fw->command_timeout_latched_s(0))) << "ENABLE clears the latch";
}

TEST_F(VirtualFirmwareTest, RepliesToEachCommandedGroupWithARollingCounterAndAcks) {
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.0);
  command({0.0, 0.0, 0.0, 0.0, 0.0});
  fw->receive_rt(0.001);
  q[3] = 0.25;
  fw->reply_rt(q.data(), qd.data(), tau.data(), false);
  hw::ReplyDecoder decoder(layout, 0);
  std::vector<hw::JointReply> replies(n);
  hw::Frame f;
  int acks = 0, frames = 0;
  while (ctrl[0]->receive_rt(f) == hw::RxResult::kFrame) {
    if (f.id() >= hw::protocol::kManagementAckBase) {
      ++acks;
      continue;
    }
    ASSERT_TRUE(decoder.decode_rt(f, replies).ok());
    ++frames;
  }
  EXPECT_EQ(acks, 7) << "one ENABLE ack per arm node";
  EXPECT_EQ(frames, 1) << "one reply per commanded group";
  EXPECT_NEAR(replies[3].position_rad, 0.25, 4e-4);  // arm wire LSB 0.38 mrad
  // Second cycle: counters advance by one, so the controller's decoder accepts it again.
  command({0.0, 0.0, 0.0, 0.0, 0.0});
  fw->receive_rt(0.002);
  fw->reply_rt(q.data(), qd.data(), tau.data(), false);
  ASSERT_EQ(ctrl[0]->receive_rt(f), hw::RxResult::kFrame);
  EXPECT_TRUE(decoder.decode_rt(f, replies).ok());
}

// Protocol §6: a reply to every command. Two commands of a group arriving in one period (a
// delayed frame released with the next one) get two replies, with consecutive counters, so the
// controller's decoder accepts both.
TEST_F(VirtualFirmwareTest, TwoCommandsInOnePeriodGetTwoReplies) {
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.0);
  command({0.0, 0.0, 0.0, 0.0, 0.0});
  command({0.0, 0.0, 0.0, 0.0, 0.0});
  fw->receive_rt(0.001);
  fw->reply_rt(q.data(), qd.data(), tau.data(), false);
  hw::ReplyDecoder decoder(layout, 0);
  std::vector<hw::JointReply> replies(n);
  hw::Frame f;
  int frames = 0;
  while (ctrl[0]->receive_rt(f) == hw::RxResult::kFrame) {
    if (f.id() >= hw::protocol::kManagementAckBase) continue;
    ASSERT_TRUE(decoder.decode_rt(f, replies).ok()) << "reply " << frames;
    ++frames;
  }
  EXPECT_EQ(frames, 2);
  // No command, no reply.
  fw->receive_rt(0.002);
  fw->reply_rt(q.data(), qd.data(), tau.data(), false);
  EXPECT_EQ(ctrl[0]->receive_rt(f), hw::RxResult::kEmpty);
}

TEST_F(VirtualFirmwareTest, OverheatingLatchesZeroTorqueAndRefusesEnableWhileHot) {
  // A motor rated 50 °C holding its full torque settles at 25 + 40 = 65 °C: it must cut out.
  FirmwareConfig hot;
  for (std::size_t j = 0; j < n; ++j) hot.motors.push_back(MotorModel::for_joint(1.0, 50.0));
  std::vector<hw::Bus*> sim_ends;
  for (auto& s : sims) sim_ends.push_back(s.get());
  fw = std::make_unique<VirtualFirmware>(layout, sim_ends, hot);
  manage(hw::protocol::Verb::kEnable);
  fw->receive_rt(0.0);
  std::vector<double> full(n, 1.0);
  for (int k = 0; k < 600; ++k) fw->heat_rt(full.data(), 1.0);  // 10 min at the limit
  ASSERT_GT(fw->temperature_C(0), 50.0);
  command({0.0, 0.0, 0.0, 0.0, 0.5});
  fw->receive_rt(600.0);
  fw->torques_rt(q.data(), qd.data(), 600.0, tau.data());
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_NE(fw->fault_bits(0) & fault::kOverTemperature, 0);
  hw::Frame ack;
  while (ctrl[0]->receive_rt(ack) == hw::RxResult::kFrame) {
  }
  manage(hw::protocol::Verb::kEnable);  // still hot: FAULT_PERSISTS, bit stays
  fw->receive_rt(600.001);
  EXPECT_NE(fw->fault_bits(0) & fault::kOverTemperature, 0);
  ASSERT_EQ(ctrl[0]->receive_rt(ack), hw::RxResult::kFrame);
  uint8_t node = 0, faults = 0;
  hw::protocol::Verb verb{};
  hw::protocol::AckStatus status{};
  ASSERT_TRUE(hw::decode_management_ack_rt(ack, node, verb, status, faults).ok());
  EXPECT_EQ(status, hw::protocol::AckStatus::kFaultPersists);
}

}  // namespace
}  // namespace mtrf::sim
