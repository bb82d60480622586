#pragma once
// Making the calling thread real-time (docs/design.md §4): SCHED_FIFO at a priority, CPU affinity,
// mlockall, a prefaulted stack. Set-up code (may allocate). Each step reports whether it worked
// and why not, so the process can say so once and go on, or refuse with --require-rt.

#include <string>
#include <vector>

namespace mtrf::rt {

struct RtSetup {
  bool enabled = true;      // false: lockstep/normal-priority run, nothing requested
  int priority = 80;        // SCHED_FIFO priority, 1..99
  int cpu = -1;             // CPU to pin to, -1: leave the affinity alone
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_bytes = 512 * 1024;
};

struct RtReport {
  bool scheduler_ok = false;
  bool affinity_ok = false;
  bool memory_locked = false;
  bool stack_prefaulted = false;
  std::vector<std::string> problems;  // one line per step that did not work, with the reason

  bool all_ok() const { return problems.empty(); }
  std::string summary() const;  // "SCHED_FIFO 80, CPU 1, memory locked" or the problems
};

// Applies `setup` to the calling thread (call it from the RT thread itself, before its loop).
RtReport apply_rt_setup(const RtSetup& setup);

}  // namespace mtrf::rt
