// Specifies hw/src/open_bus.cpp: both sides of the sim reach the same segment from one BusSpec.
#include "mtrf/hw/open_bus.hpp"

#include <chrono>
#include <unistd.h>

#include <gtest/gtest.h>

#include "mtrf/hw/socketcan_bus.hpp"

namespace mtrf::hw {
namespace {

using namespace std::chrono_literals;

TEST(OpenBus, ShmBackendConnectsControllerAndSimOfTheSameBusSpec) {
  const BusSpec spec{"arm", "can0", BusKind::kCanFd, 1'000'000, 5'000'000};
  const std::string robot = "openbus" + std::to_string(getpid());
  auto ctrl = open_bus(spec, Backend::kShm, robot, ShmRole::kController);
  auto sim = open_bus(spec, Backend::kShm, robot, ShmRole::kSim);
  EXPECT_EQ(std::string(ctrl->name()), "/mtrf." + robot + ".arm");
  Frame f;
  f.can.can_id = 0x80;
  f.can.len = 64;
  f.can.flags = CANFD_FDF | CANFD_BRS;
  ASSERT_EQ(ctrl->send_rt(f), TxResult::kOk);
  ctrl->flush_rt();
  ASSERT_EQ(sim->wait_rt(1s), WaitResult::kReady);
  Frame got;
  ASSERT_EQ(sim->receive_rt(got), RxResult::kFrame);
  EXPECT_EQ(got.can.len, 64);
}

TEST(OpenBus, SocketCanBackendWithoutKernelSupportThrowsUnavailable) {
  std::string why;
  if (SocketCanBus::kernel_supports_can(&why)) GTEST_SKIP() << "this kernel has SocketCAN";
  const BusSpec spec{"arm", "vcan0", BusKind::kCanFd, 1'000'000, 5'000'000};
  EXPECT_THROW(open_bus(spec, Backend::kSocketCan, "r", ShmRole::kController),
               SocketCanUnavailable);
}

}  // namespace
}  // namespace mtrf::hw
