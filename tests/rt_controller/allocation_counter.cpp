#include "allocation_counter.hpp"

#include <cstdlib>
#include <new>

namespace {
thread_local bool t_counting = false;
thread_local uint64_t t_count = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (t_counting) ++t_count;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (t_counting) ++t_count;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t /*n*/) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t /*n*/) noexcept {
  std::free(p);
}

namespace mtrf::rt::testing {

void start_counting_allocations() {
  t_count = 0;
  t_counting = true;
}

uint64_t stop_counting_allocations() {
  t_counting = false;
  return t_count;
}

}  // namespace mtrf::rt::testing
