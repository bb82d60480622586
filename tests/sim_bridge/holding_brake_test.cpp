// The arm's holding brakes in the simulator (docs/robot_description.md `holding_brake_Nm`,
// docs/safety.md "Stop categories"): a drive that has lost power (UNDER_VOLTAGE, what the e-stop
// chain does to every drive) or shut down on a driver fault leaves its joint braked where it is,
// on the hand-arm robot in the basketball scene, under gravity; the same arm with its drives
// merely disabled, or timed out on a command gap (no brake engaged), falls.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/hw/loopback_bus.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sim_bridge/simulation.hpp"
#include "mtrf/sim_bridge/virtual_firmware.hpp"

namespace mtrf::sim {
namespace {

constexpr double kPeriod_s = 0.001;
constexpr double kWatch_s = 5.0;
// A brake rated at the joint's effort holds the arm's gravity load: what MuJoCo's friction
// constraint lets creep in 5 s (about 1e-5 rad) stays far below the soft margin (0.05 rad).
constexpr double kBrakedDrift_rad = 0.001;
// Limp, the arm falls: at least one joint moves this far within the same 5 s.
constexpr double kLimpFall_rad = 0.1;

class HoldingBrake : public ::testing::Test {
 protected:
  HoldingBrake()
      : d(robot::load_description(std::string(MTRF_SOURCE_DIR) +
                                  "/config/robots/dhand_sawyer.yaml")),
        layout(robot::to_hw_layout(d)),
        sim(std::string(MTRF_SOURCE_DIR) + "/models/scenes/basketball.xml", d) {
    std::vector<hw::Bus*> sim_ends;
    for (std::size_t b = 0; b < layout.buses.size(); ++b) {
      auto [c, s] = hw::LoopbackBus::make_pair(256);
      sim_ends.push_back(s.get());
      ctrl.push_back(std::move(c));
      sims.push_back(std::move(s));
    }
    FirmwareConfig config;
    for (const robot::Joint& j : d.joints) {
      config.motors.push_back(MotorModel::for_joint(j.limits.torque_Nm, j.limits.temperature_max_C,
                                                    j.holding_brake_Nm));
    }
    firmware = std::make_unique<VirtualFirmware>(layout, sim_ends, config);
  }
  // Largest move of any arm joint over kWatch_s of physics with no command.
  double arm_move_rad() {
    const std::vector<double> q0(sim.q(), sim.q() + d.joints.size());
    double worst = 0;
    for (int k = 0; k < static_cast<int>(kWatch_s / kPeriod_s); ++k) {
      sim.step(*firmware, kPeriod_s);
      for (int j : d.arm_joints()) {
        worst = std::max(worst, std::abs(sim.q()[j] - q0[static_cast<std::size_t>(j)]));
      }
    }
    return worst;
  }
  robot::Description d;
  hw::Layout layout;
  Simulation sim;
  std::vector<std::unique_ptr<hw::LoopbackBus>> ctrl, sims;
  std::unique_ptr<VirtualFirmware> firmware;
};

TEST_F(HoldingBrake, ShippedArmJointsCarryABrakeOfTheirEffortAndTheHandNone) {
  for (const robot::Joint& j : d.joints) {
    EXPECT_EQ(j.holding_brake_Nm, j.kind == robot::JointKind::arm ? j.limits.torque_Nm : 0.0)
        << j.name;
  }
}

TEST_F(HoldingBrake, ADriveWithoutPowerHoldsItsArmJointWhereItIs) {
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    firmware->inject_fault_bits(static_cast<int>(j), hw::protocol::fault::kUnderVoltage);
  }
  EXPECT_LT(arm_move_rad(), kBrakedDrift_rad);
}

TEST_F(HoldingBrake, ADriveShutDownByADriverFaultHoldsItsArmJointWhereItIs) {
  for (int j : d.arm_joints()) firmware->inject_fault_bits(j, hw::protocol::fault::kDriverFault);
  EXPECT_LT(arm_move_rad(), kBrakedDrift_rad);
}

TEST_F(HoldingBrake, ADisabledDriveWithPowerLeavesItsJointLimpAndTheArmFalls) {
  EXPECT_GT(arm_move_rad(), kLimpFall_rad) << "the brake engages on a drive's own fault only";
}

TEST_F(HoldingBrake, ACommandTimeoutLeavesItsJointLimpAndTheArmFalls) {
  for (int j : d.arm_joints()) firmware->inject_fault_bits(j, hw::protocol::fault::kCommandTimeout);
  EXPECT_GT(arm_move_rad(), kLimpFall_rad) << "the controller clears a timeout; no brake";
}

}  // namespace
}  // namespace mtrf::sim
