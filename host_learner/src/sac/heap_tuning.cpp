#include "mtrf/sac/heap_tuning.hpp"

#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mtrf::sac {

bool retain_freed_heap_memory() {
  static std::once_flag once;
  static bool in_effect = false;
  std::call_once(once, [] {
#if defined(__GLIBC__)
    // 32 MiB is the largest mmap threshold glibc accepts on 64-bit (HEAP_MAX_SIZE / 2).
    in_effect =
        mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 128 << 20) == 1;
#endif
  });
  return in_effect;
}

}  // namespace mtrf::sac
