#pragma once
// Test helper: counts heap allocations (operator new and malloc-family calls through new) made
// by the calling thread between start() and stop(). Its .cpp replaces the global operator new of
// the test executable that links it.

#include <cstdint>

namespace mtrf::rt::testing {

void start_counting_allocations();
uint64_t stop_counting_allocations();  // allocations by this thread since start

}  // namespace mtrf::rt::testing
