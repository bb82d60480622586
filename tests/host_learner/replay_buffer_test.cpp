#include "mtrf/sac/replay_buffer.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_path.hpp"

namespace mtrf::sac {
namespace {

using ::testing::HasSubstr;
constexpr int kObs = 3, kAct = 2;

// Transition number k: every value encodes k, so a read-back names the transition it came from.
void append_numbered(ReplayBuffer& rb, int k) {
  const float f = static_cast<float>(k);
  const std::vector<float> obs{f, f + 0.1f, f + 0.2f};
  const std::vector<float> act{-f, -f - 0.5f};
  const std::vector<float> next{f + 1.0f, f + 1.1f, f + 1.2f};
  rb.append(obs, act, 10.0f * f, next, k % 2 == 1);
}

void expect_numbered(const ReplayBuffer& rb, std::int64_t i, int k) {
  const auto t = rb.at(i);
  const float f = static_cast<float>(k);
  EXPECT_EQ(t.obs[0], f) << "slot " << i;
  EXPECT_EQ(t.obs[2], f + 0.2f);
  EXPECT_EQ(t.action[1], -f - 0.5f);
  EXPECT_EQ(t.reward, 10.0f * f);
  EXPECT_EQ(t.next_obs[0], f + 1.0f);
  EXPECT_EQ(t.done, k % 2 == 1);
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ReplayFileError& e) {
    return e.what();
  }
  return "(no ReplayFileError)";
}

TEST(ReplayBuffer, StoresTransitionsInOrderUntilFull) {
  auto rb = ReplayBuffer::in_memory(kObs, kAct, 5);
  for (int k = 0; k < 4; ++k) append_numbered(rb, k);
  EXPECT_EQ(rb.size(), 4);
  for (int k = 0; k < 4; ++k) expect_numbered(rb, k, k);
}

TEST(ReplayBuffer, DropsTheOldestTransitionWhenFull) {
  auto rb = ReplayBuffer::in_memory(kObs, kAct, 5);
  for (int k = 0; k < 13; ++k) append_numbered(rb, k);
  EXPECT_EQ(rb.size(), 5);
  EXPECT_EQ(rb.total_appended(), 13);
  for (int i = 0; i < 5; ++i) expect_numbered(rb, i, 8 + i);
}

TEST(ReplayBuffer, RefusesWronglySizedTransitions) {
  auto rb = ReplayBuffer::in_memory(kObs, kAct, 5);
  const std::vector<float> two{1.0f, 2.0f}, three{1.0f, 2.0f, 3.0f};
  EXPECT_THROW(rb.append(two, two, 0.0f, three, false), std::invalid_argument);
  EXPECT_EQ(rb.size(), 0);
}

TEST(ReplayBuffer, SamplesUniformlyOverStoredTransitions) {
  auto rb = ReplayBuffer::in_memory(kObs, kAct, 10);
  for (int k = 0; k < 14; ++k) append_numbered(rb, k);  // holds 4..13
  Rng rng(1);
  TransitionBatch batch;
  std::vector<int> counts(14, 0);
  constexpr int kDraws = 200, kBatch = 500;
  for (int d = 0; d < kDraws; ++d) {
    rb.sample(kBatch, rng, batch);
    for (int b = 0; b < kBatch; ++b) {
      const int k = static_cast<int>(batch.obs(0, b));
      ASSERT_GE(k, 4);
      ASSERT_LE(k, 13);
      ++counts[static_cast<std::size_t>(k)];
      ASSERT_EQ(batch.reward(b), 10.0f * static_cast<float>(k));
      ASSERT_EQ(batch.next_obs(0, b), static_cast<float>(k) + 1.0f);
      ASSERT_EQ(batch.done(b), k % 2 == 1 ? 1.0f : 0.0f);
    }
  }
  // 100000 draws over 10 items: 10000 expected each, sd ~95; 5 sd bound.
  for (int k = 4; k < 14; ++k) EXPECT_NEAR(counts[static_cast<std::size_t>(k)], 10000, 500);
}

TEST(ReplayBuffer, ReopenedFileHoldsEveryCommittedTransition) {
  testing::TempPath path("replay");
  {
    auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 8);
    for (int k = 0; k < 11; ++k) append_numbered(rb, k);
  }
  auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 8);
  EXPECT_EQ(rb.size(), 8);
  EXPECT_EQ(rb.total_appended(), 11);
  for (int i = 0; i < 8; ++i) expect_numbered(rb, i, 3 + i);
  append_numbered(rb, 11);
  expect_numbered(rb, 7, 11);
}

TEST(ReplayBuffer, KilledProcessLosesNoCommittedTransition) {
  // Fault: the writer is SIGKILLed right after its 1000th append, with no destructor, msync or
  // fsync. Expected: a reopen in the parent sees all 1000 transitions, bit for bit.
  testing::TempPath path("replay");
  { auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 4096); }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 4096);
    for (int k = 0; k < 1000; ++k) append_numbered(rb, k);
    ::raise(SIGKILL);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);
  auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 4096);
  ASSERT_EQ(rb.size(), 1000);
  for (int i = 0; i < 1000; ++i) expect_numbered(rb, i, i);
}

TEST(ReplayBuffer, TornWriteInTheNextSlotLeavesCommittedTransitionsIntact) {
  // Fault: a writer dies halfway through writing a record into a full buffer, i.e. the slot after
  // the newest holds garbage and the count was not published. Expected: all `capacity` committed
  // transitions, including the oldest, read back unchanged.
  testing::TempPath path("replay");
  constexpr int kCap = 6;
  {
    auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, kCap);
    for (int k = 0; k < 9; ++k) append_numbered(rb, k);
  }
  const std::size_t record_bytes = (2 * kObs + kAct + 2) * sizeof(float);
  const std::size_t next_slot = 9 % (kCap + 1);
  {
    std::fstream f(path.str(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(ReplayBuffer::kHeaderBytes + next_slot * record_bytes));
    const std::vector<char> garbage(record_bytes / 2, '\x7f');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, kCap);
  ASSERT_EQ(rb.size(), kCap);
  for (int i = 0; i < kCap; ++i) expect_numbered(rb, i, 3 + i);
}

TEST(ReplayBuffer, RefusesAFileWithOtherDimensionsNamingBoth) {
  testing::TempPath path("replay");
  { auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }
  const auto msg = what_of([&] { ReplayBuffer::open_file(path.str(), 60, 22, 8); });
  EXPECT_THAT(msg, HasSubstr(path.str()));
  EXPECT_THAT(msg, HasSubstr("obs_dim 3"));
  EXPECT_THAT(msg, HasSubstr("expects obs_dim 60"));
  EXPECT_THAT(what_of([&] { ReplayBuffer::open_file(path.str(), kObs, kAct, 9); }),
              HasSubstr("capacity 8"));
}

TEST(ReplayBuffer, RefusesTruncatedCorruptAndForeignFiles) {
  testing::TempPath path("replay");
  { auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }
  const auto full = std::filesystem::file_size(path.str());
  std::filesystem::resize_file(path.str(), full - 4);
  EXPECT_THAT(what_of([&] { ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }),
              HasSubstr("truncated"));
  std::filesystem::resize_file(path.str(), 20);
  EXPECT_THAT(what_of([&] { ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }),
              HasSubstr("truncated"));

  std::filesystem::remove(path.str());
  { auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }
  {
    std::fstream f(path.str(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(16);  // obs_dim field
    const char bad = 4;
    f.write(&bad, 1);
  }
  EXPECT_THAT(what_of([&] { ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }),
              HasSubstr("checksum"));
  {
    std::fstream f(path.str(), std::ios::in | std::ios::out | std::ios::binary);
    f.write("NOTMTRF!", 8);
  }
  EXPECT_THAT(what_of([&] { ReplayBuffer::open_file(path.str(), kObs, kAct, 8); }),
              HasSubstr("magic"));
}

TEST(ReplayBuffer, ReopensALargeFileInWellUnderASecond) {
  // A 100k-transition buffer at the valve family's sizes (obs 60, act 22): ~58 MB.
  testing::TempPath path("replay");
  constexpr int kO = 60, kA = 22, kCap = 100000;
  {
    auto rb = ReplayBuffer::open_file(path.str(), kO, kA, kCap);
    const std::vector<float> obs(kO, 0.5f), act(kA, -0.5f);
    for (int k = 0; k < kCap; ++k) rb.append(obs, act, static_cast<float>(k), obs, false);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto rb = ReplayBuffer::open_file(path.str(), kO, kA, kCap);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(rb.size(), kCap);
  EXPECT_EQ(rb.at(kCap - 1).reward, static_cast<float>(kCap - 1));
  EXPECT_LT(seconds, 0.1);
}

TEST(ReplayBuffer, SyncSucceedsOnAFileAndIsANoOpInMemory) {
  testing::TempPath path("replay");
  auto rb = ReplayBuffer::open_file(path.str(), kObs, kAct, 8);
  append_numbered(rb, 0);
  EXPECT_NO_THROW(rb.sync());
  auto mem = ReplayBuffer::in_memory(kObs, kAct, 8);
  EXPECT_NO_THROW(mem.sync());
}

}  // namespace
}  // namespace mtrf::sac
