#include "mtrf/rt_controller/rt_setup.hpp"

#include <cerrno>
#include <cstring>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <system_error>

namespace mtrf::rt {
namespace {

std::string reason(int err) {
  return std::generic_category().message(err);
}

// Touches `bytes` of stack so later cycles never page-fault on it (with mlockall it stays).
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  unsigned char probe[kChunk];
  std::memset(probe, 0, sizeof(probe));
  asm volatile("" : : "r"(probe) : "memory");  // keep the writes: they are the point
  if (bytes > kChunk) prefault_stack(bytes - kChunk);
}

}  // namespace

std::string RtReport::summary() const {
  if (!problems.empty()) {
    std::string s;
    for (const auto& p : problems) s.append(s.empty() ? "" : "; ").append(p);
    return s;
  }
  return "real-time set-up complete (SCHED_FIFO, affinity, memory locked, stack prefaulted)";
}

RtReport apply_rt_setup(const RtSetup& setup) {
  RtReport r;
  if (!setup.enabled) return r;

  if (setup.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      r.problems.push_back("mlockall failed (" + reason(errno) +
                           "): raise the memlock limit (docs/operations.md)");
    }
  }
  prefault_stack(setup.prefault_stack_bytes);
  r.stack_prefaulted = true;

  if (setup.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(setup.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (err == 0) {
      r.affinity_ok = true;
    } else {
      r.problems.push_back("pinning to CPU " + std::to_string(setup.cpu) + " failed (" +
                           reason(err) + ")");
    }
  } else {
    r.affinity_ok = true;
  }

  sched_param param{};
  param.sched_priority = setup.priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err == 0) {
    r.scheduler_ok = true;
  } else {
    r.problems.push_back("SCHED_FIFO priority " + std::to_string(setup.priority) + " refused (" +
                         reason(err) +
                         "): needs CAP_SYS_NICE or an rtprio limit (docs/operations.md)");
  }
  return r;
}

}  // namespace mtrf::rt
