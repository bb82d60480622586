// docs/design.md §7 reference layouts (fixtures for tests, benchmarks and docs).
#include "mtrf/hw/reference_layout.hpp"

namespace mtrf::hw {
namespace {

using protocol::ScaleClass;

// Sawyer j0..j6 efforts 80/80/40/40/9/9/9 N·m (docs/design.md §10).
constexpr ScaleClass kArmScale[7] = {
    ScaleClass::kArm80Nm, ScaleClass::kArm80Nm, ScaleClass::kArm40Nm, ScaleClass::kArm40Nm,
    ScaleClass::kArm9Nm,  ScaleClass::kArm9Nm,  ScaleClass::kArm9Nm};

std::vector<JointNode> joints(const std::string& arm, const std::string& f12,
                              const std::string& f34) {
  std::vector<JointNode> j;
  j.reserve(23);
  for (int i = 0; i < 7; ++i) {
    j.push_back({"arm_j" + std::to_string(i), arm, static_cast<std::uint8_t>(1 + i), kArmScale[i]});
  }
  const char* fingers[4] = {"ff", "mf", "rf", "th"};
  for (int f = 0; f < 4; ++f) {
    for (int k = 0; k < 4; ++k) {
      const std::string& bus = f < 2 ? f12 : f34;
      // Node ids: unique per bus; on the shared classic bus they continue after the arm's.
      const int base = (arm == f12) ? 8 + 4 * f : 1 + 4 * (f % 2);
      j.push_back({std::string(fingers[f]) + "_j" + std::to_string(k), bus,
                   static_cast<std::uint8_t>(base + k), ScaleClass::kFinger});
    }
  }
  return j;
}

}  // namespace

Layout reference_fd_layout() {
  std::vector<BusSpec> buses = {
      {"arm", "can0", BusKind::kCanFd, 1'000'000, 5'000'000},
      {"fingers12", "can1", BusKind::kCanFd, 1'000'000, 5'000'000},
      {"fingers34", "can2", BusKind::kCanFd, 1'000'000, 5'000'000},
  };
  return make_layout(std::move(buses), joints("arm", "fingers12", "fingers34"));
}

Layout reference_single_classic_layout() {
  std::vector<BusSpec> buses = {{"all", "can0", BusKind::kClassic, 1'000'000, 1'000'000}};
  return make_layout(std::move(buses), joints("all", "all", "all"));
}

}  // namespace mtrf::hw
