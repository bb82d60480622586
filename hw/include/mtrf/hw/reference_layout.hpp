#pragma once
// The reference layout of docs/design.md §7 for the 7-joint Sawyer arm + 16-joint D'Hand, used by tests,
// benchmarks and the protocol document. The robot itself is described by its YAML file; this is a
// fixture, not a source of truth for the controller.

#include "mtrf/hw/layout.hpp"

namespace mtrf::hw {

// Three CAN FD buses at 1 Mbit/s arbitration / 5 Mbit/s data: "arm" (7 joints, can0),
// "fingers12" (8 joints, can1), "fingers34" (8 joints, can2); one group per bus.
Layout reference_fd_layout();

// The same 23 joints on one classic 1 Mbit/s bus "all" (can0): must fail the budget at 1 kHz.
Layout reference_single_classic_layout();

}  // namespace mtrf::hw
