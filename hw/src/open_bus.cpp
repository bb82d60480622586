#include "mtrf/hw/open_bus.hpp"

#include "mtrf/hw/socketcan_bus.hpp"

namespace mtrf::hw {

std::unique_ptr<Bus> open_bus(const BusSpec& spec, Backend backend, std::string_view robot_id,
                              ShmRole role) {
  if (backend == Backend::kSocketCan) {
    return std::make_unique<SocketCanBus>(
        SocketCanOptions{spec.interface, spec.kind == BusKind::kCanFd, false});
  }
  ShmBusOptions o;
  o.name = ShmBus::segment_name(robot_id, spec.name);
  o.role = role;
  return std::make_unique<ShmBus>(std::move(o));
}

}  // namespace mtrf::hw
