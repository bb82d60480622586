#pragma once
// Set-up helper: opens the Bus backend for one BusSpec, so the controller (robot or sim) and
// sim_bridge derive the same names from the robot description. Throws what the backend throws.

#include <memory>
#include <string_view>

#include "mtrf/hw/bus.hpp"
#include "mtrf/hw/layout.hpp"
#include "mtrf/hw/shm_bus.hpp"

namespace mtrf::hw {

enum class Backend : std::uint8_t {
  kSocketCan,  // spec.interface (e.g. can0); CAN FD enabled when spec.kind == kCanFd
  kShm,        // ShmBus::segment_name(robot_id, spec.name), in `role`
};

std::unique_ptr<Bus> open_bus(const BusSpec& spec, Backend backend, std::string_view robot_id,
                              ShmRole role);

}  // namespace mtrf::hw
