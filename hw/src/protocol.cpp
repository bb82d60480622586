#include "mtrf/hw/protocol.hpp"

namespace mtrf::hw::protocol {

const char* to_string(ScaleClass c) noexcept {
  switch (c) {
    case ScaleClass::kArm80Nm: return "arm_80Nm";
    case ScaleClass::kArm40Nm: return "arm_40Nm";
    case ScaleClass::kArm9Nm: return "arm_9Nm";
    case ScaleClass::kFinger: return "finger";
  }
  return "unknown";
}

}  // namespace mtrf::hw::protocol
