#include "mtrf/sac/heap_tuning.hpp"

#include <sys/resource.h>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace mtrf::sac {
namespace {

long minor_page_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// The sanitizers replace glibc's allocator, which then ignores mallopt.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kGlibcAllocator = false;
#elif defined(__GLIBC__)
constexpr bool kGlibcAllocator = true;
#else
constexpr bool kGlibcAllocator = false;
#endif

TEST(HeapTuning, IsInEffectWithGlibcAndIdempotent) {
  if (!kGlibcAllocator) GTEST_SKIP() << "not glibc's allocator: the thresholds do not exist";
  EXPECT_TRUE(retain_freed_heap_memory());
  EXPECT_TRUE(retain_freed_heap_memory());
}

TEST(HeapTuning, RepeatedLargeProductsStopFaultingInFreshPages) {
  // A 256x256 by 256x256 float product needs > 128 KiB of packing buffers per call.
  if (!kGlibcAllocator || !retain_freed_heap_memory()) GTEST_SKIP() << "not glibc's allocator";
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(256, 256),
                        b = Eigen::MatrixXf::Random(256, 256);
  Eigen::MatrixXf c(256, 256);
  for (int i = 0; i < 5; ++i) c.noalias() = a * b;  // warm-up: the heap grows once
  const long before = minor_page_faults();
  for (int i = 0; i < 200; ++i) c.noalias() = a * b;
  // Untuned glibc: ~64 faults per product (256 KiB of fresh pages); tuned: none after warm-up.
  EXPECT_LT(minor_page_faults() - before, 200);
}

}  // namespace
}  // namespace mtrf::sac
