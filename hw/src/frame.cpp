#include "mtrf/hw/frame.hpp"

#include <ctime>

namespace mtrf::hw {
namespace {
std::int64_t now(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

std::int64_t realtime_now_ns() noexcept {
  return now(CLOCK_REALTIME);
}
std::int64_t monotonic_now_ns() noexcept {
  return now(CLOCK_MONOTONIC);
}

}  // namespace mtrf::hw
