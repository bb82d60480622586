#pragma once
// Test helper: the largest single operator-new request made between start() and stop().
// Its .cpp replaces the global operator new of the test executable that links it.

#include <cstddef>

namespace mtrf::msg::testing {

void start_tracking_allocations();
std::size_t stop_tracking_allocations();  // returns the largest request in bytes

}  // namespace mtrf::msg::testing
