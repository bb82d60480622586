#include "mtrf/sac/threads.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace mtrf::sac {
namespace {

TEST(Threads, SetNumThreadsReportsTheCountInEffect) {
  EXPECT_EQ(set_num_threads(1), 1);
  EXPECT_EQ(num_threads(), 1);
#ifdef _OPENMP
  EXPECT_EQ(set_num_threads(2), 2);
  EXPECT_EQ(num_threads(), 2);
  set_num_threads(1);
#endif
}

TEST(Threads, RejectsFewerThanOneThread) {
  EXPECT_THROW(set_num_threads(0), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::sac
