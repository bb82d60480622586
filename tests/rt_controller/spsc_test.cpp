#include "mtrf/rt_controller/spsc.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include <gtest/gtest.h>

namespace mtrf::rt {
namespace {

// A value whose fields must always agree: a torn read would break the invariant.
struct Stamped {
  int64_t seq = 0;
  std::array<int64_t, 32> copies{};
};

TEST(Mailbox, ReaderSeesNothingUntilTheFirstWrite) {
  Mailbox<int> box;
  int out = 7;
  EXPECT_FALSE(box.read(out));
  EXPECT_EQ(out, 7);
  box.write(1);
  EXPECT_TRUE(box.read(out));
  EXPECT_EQ(out, 1);
  EXPECT_FALSE(box.read(out)) << "a value is delivered once";
}

TEST(Mailbox, ReaderAlwaysGetsTheNewestValue) {
  Mailbox<int> box;
  for (int i = 0; i < 10; ++i) box.write(i);
  int out = -1;
  EXPECT_TRUE(box.read(out));
  EXPECT_EQ(out, 9);
}

TEST(Mailbox, ConcurrentReadsAreNeverTornAndNeverGoBackwards) {
  Mailbox<Stamped> box;
  constexpr int64_t kWrites = 200'000;
  std::thread writer([&] {
    Stamped s;
    for (int64_t i = 1; i <= kWrites; ++i) {
      s.seq = i;
      s.copies.fill(i);
      box.write(s);
    }
  });
  int64_t last = 0;
  int64_t reads = 0;
  Stamped got;
  while (last < kWrites) {
    if (!box.read(got)) continue;
    ++reads;
    for (int64_t c : got.copies) ASSERT_EQ(c, got.seq) << "torn value";
    ASSERT_GT(got.seq, last) << "went backwards";
    last = got.seq;
  }
  writer.join();
  EXPECT_GT(reads, 0);
}

TEST(Ring, DeliversInOrderAndCountsDropsWhenFull) {
  Ring<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));
  EXPECT_EQ(ring.dropped(), 1U);
  int out = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(ring.pop(out));
}

TEST(Ring, ConcurrentProducerAndConsumerLoseNothingThatWasAccepted) {
  Ring<int64_t, 64> ring;
  constexpr int64_t kItems = 300'000;
  std::atomic<int64_t> accepted{0};
  std::thread producer([&] {
    for (int64_t i = 0; i < kItems; ++i) {
      while (!ring.push(i)) {
      }
      accepted.fetch_add(1);
    }
  });
  int64_t expected = 0;
  int64_t v = 0;
  while (expected < kItems) {
    if (ring.pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(accepted.load(), kItems);
}

}  // namespace
}  // namespace mtrf::rt
