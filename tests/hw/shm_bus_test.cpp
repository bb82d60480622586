// Specifies hw/src/shm_bus.cpp with two real processes (fork): lockstep and free-running traffic,
// peer death by SIGKILL, stale segments from crashed runs. Every wait is bounded; a child that
// outlives its test is SIGKILLed.
#include "mtrf/hw/shm_bus.hpp"

#include <atomic>
#include <chrono>
#include <fcntl.h>
#include <functional>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/hw/codec.hpp"
#include "mtrf/hw/reference_layout.hpp"

namespace mtrf::hw {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string unique_name(const char* tag) {
  static int n = 0;
  return "/mtrf_test_" + std::to_string(getpid()) + "_" + tag + "_" + std::to_string(n++);
}

// Runs `body` in a child process; its return value is the exit status.
pid_t spawn(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    int rc = 100;
    try {
      rc = body();
    } catch (...) {
      rc = 101;
    }
    _exit(rc);
  }
  return pid;
}

// Waits at most `limit` for the child; SIGKILLs it after that. Returns the exit status, or -signal.
int reap(pid_t pid, std::chrono::milliseconds limit = 5000ms) {
  const auto deadline = Clock::now() + limit;
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (Clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "child " << pid << " did not finish within " << limit.count() << " ms";
      break;
    }
    std::this_thread::sleep_for(1ms);
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : -1000;
}

// A pipe on which children report "attached" so the parent never races their open.
struct ReadyPipe {
  int fd[2] = {-1, -1};
  ReadyPipe() { EXPECT_EQ(pipe(fd), 0); }
  ~ReadyPipe() {
    close(fd[0]);
    close(fd[1]);
  }
  void signal() const { (void)!write(fd[1], "r", 1); }
  // Waits for n signals, at most `limit`; true if all arrived.
  bool wait(int n, std::chrono::milliseconds limit = 3000ms) const {
    const auto deadline = Clock::now() + limit;
    for (int got = 0; got < n;) {
      pollfd p{fd[0], POLLIN, 0};
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      char c;
      if (read(fd[0], &c, 1) == 1) ++got;
    }
    return true;
  }
};

bool segment_exists(const std::string& name) {
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) return false;
  close(fd);
  return true;
}

// A minimal motor firmware on bus 0 of the reference layout: answers every command frame with a
// reply whose position is the commanded position, counter +1 per reply.
int run_echo_firmware(const std::string& name, int cycles) {
  const Layout layout = reference_fd_layout();
  ShmBus bus({name, ShmRole::kSim});
  std::vector<JointCommand> cmd(layout.joint_count());
  std::vector<JointReply> rep(layout.joint_count());
  std::uint8_t counter = 0;
  for (int k = 0; k < cycles; ++k) {
    if (bus.wait_rt(2s) != WaitResult::kReady) return 2;
    Frame f;
    while (bus.receive_rt(f) == RxResult::kFrame) {
      const DecodeResult d = decode_command_rt(layout, 0, f, cmd);
      if (!d.ok()) return 3;
      for (std::uint16_t j : layout.buses[0].groups[static_cast<std::size_t>(d.group)].joints) {
        rep[j].position_rad = cmd[j].position_rad;
        rep[j].counter = counter;
      }
      ++counter;
      Frame out;
      if (encode_reply_rt(layout, 0, static_cast<std::size_t>(d.group), rep, out) !=
          EncodeStatus::kOk) {
        return 4;
      }
      if (bus.send_rt(out) != TxResult::kOk) return 5;
    }
    bus.flush_rt();
  }
  return 0;
}

TEST(ShmBus, LockstepControllerAndSimExchangeTwoThousandCyclesInTwoProcesses) {
  const std::string name = unique_name("lockstep");
  constexpr int kCycles = 2000;
  const pid_t child = spawn([&] { return run_echo_firmware(name, kCycles); });
  const Layout layout = reference_fd_layout();
  {
    ShmBus bus({name, ShmRole::kController});
    ASSERT_TRUE(bus.wait_for_peer(2000ms));
    ReplyDecoder decoder(layout, 0);
    std::vector<JointCommand> cmd(layout.joint_count());
    std::vector<JointReply> rep(layout.joint_count());
    for (int k = 0; k < kCycles; ++k) {
      cmd[0].position_rad = 0.001 * (k % 1000);
      Frame f;
      ASSERT_EQ(encode_command_rt(layout, 0, 0, cmd, f), EncodeStatus::kOk);
      ASSERT_EQ(bus.send_rt(f), TxResult::kOk);
      bus.flush_rt();
      ASSERT_EQ(bus.wait_rt(1s), WaitResult::kReady) << "cycle " << k;
      ASSERT_EQ(bus.receive_rt(f), RxResult::kFrame) << "cycle " << k;
      const DecodeResult d = decoder.decode_rt(f, rep);
      ASSERT_TRUE(d.ok()) << "cycle " << k << ": " << to_string(d.status);
      EXPECT_NEAR(rep[0].position_rad, cmd[0].position_rad, 12.5 / 32767);
      // Exactly one reply per cycle (after the last one the sim may already have exited).
      EXPECT_NE(bus.receive_rt(f), RxResult::kFrame) << "cycle " << k;
    }
    EXPECT_EQ(bus.stats_rt().tx_frames, static_cast<std::uint64_t>(kCycles));
    EXPECT_EQ(bus.stats_rt().rx_frames, static_cast<std::uint64_t>(kCycles));
  }
  EXPECT_EQ(reap(child), 0);
  EXPECT_FALSE(segment_exists(name)) << "the last side to close unlinks the segment";
}

TEST(ShmBus, FreeRunningStreamDeliversTwoHundredThousandFramesInOrderWithoutLoss) {
  const std::string name = unique_name("free");
  constexpr std::uint32_t kFrames = 200000;
  const pid_t child = spawn([&] {
    ShmBus bus({name, ShmRole::kSim, 256});
    if (!bus.wait_for_peer(2000ms)) return 2;
    const auto deadline = Clock::now() + 10s;
    for (std::uint32_t i = 0; i < kFrames;) {
      Frame f;
      f.can.can_id = 0x180;
      f.can.len = 8;
      std::memcpy(f.can.data, &i, sizeof i);
      const TxResult r = bus.send_rt(f);
      if (r == TxResult::kOk) {
        ++i;
      } else if (r == TxResult::kQueueFull) {
        if (Clock::now() > deadline) return 3;
        sched_yield();
      } else {
        return 4;
      }
    }
    // Stay attached until the controller has drained everything.
    return bus.wait_rt(5s) == WaitResult::kReady ? 0 : 5;
  });
  ShmBus bus({name, ShmRole::kController, 256});
  ASSERT_TRUE(bus.wait_for_peer(2000ms));
  std::uint32_t expected = 0;
  const auto deadline = Clock::now() + 10s;
  while (expected < kFrames && Clock::now() < deadline) {
    Frame f;
    const RxResult r = bus.receive_rt(f);
    if (r == RxResult::kFrame) {
      std::uint32_t got = 0;
      std::memcpy(&got, f.can.data, sizeof got);
      ASSERT_EQ(got, expected);
      ++expected;
    } else {
      ASSERT_EQ(r, RxResult::kEmpty);
      sched_yield();
    }
  }
  EXPECT_EQ(expected, kFrames);
  bus.flush_rt();  // release the producer
  EXPECT_EQ(reap(child), 0);
}

// Child attaches in `child_role`, announces itself with one flushed batch, then hangs. The parent
// blocks in wait_rt with a long timeout; a thread SIGKILLs the child; the parent must report
// kPeerLost within the deadline (the child is not reaped before, so it is a zombie meanwhile).
void expect_death_detected(ShmRole parent_role) {
  const std::string name = unique_name("death");
  const ShmRole child_role =
      parent_role == ShmRole::kController ? ShmRole::kSim : ShmRole::kController;
  const pid_t child = spawn([&] {
    ShmBus bus({name, child_role});
    if (!bus.wait_for_peer(2000ms)) return 2;
    bus.flush_rt();
    for (;;) pause();
  });
  ShmBus bus({name, parent_role});
  ASSERT_EQ(bus.wait_rt(2s), WaitResult::kReady);
  EXPECT_EQ(bus.peer_state_rt(), PeerState::kAlive);
  std::atomic<std::int64_t> killed_at{0};
  std::thread killer([&] {
    std::this_thread::sleep_for(30ms);
    killed_at = monotonic_now_ns();
    kill(child, SIGKILL);
  });
  const WaitResult r = bus.wait_rt(10s);
  const std::int64_t detected_at = monotonic_now_ns();
  killer.join();
  EXPECT_EQ(r, WaitResult::kPeerLost);
  const double latency_ms = (detected_at - killed_at.load()) / 1e6;
  // Deadline: kPeerCheckPeriod (2 ms) plus generous scheduling slack for a loaded 2-core machine
  // (typically < 1 ms here).
  EXPECT_LT(latency_ms, 250.0) << "peer death detected after " << latency_ms << " ms";
  std::printf("[ MEASURED ] peer death detected %.3f ms after SIGKILL\n", latency_ms);
  EXPECT_EQ(bus.peer_state_rt(), PeerState::kLost);
  Frame f;
  f.can.len = 8;
  EXPECT_EQ(bus.send_rt(f), TxResult::kPeerLost);
  EXPECT_EQ(bus.receive_rt(f), RxResult::kPeerLost);
  EXPECT_EQ(reap(child), -SIGKILL);
}

TEST(ShmBus, ControllerReportsKilledSimWithinTwoHundredFiftyMilliseconds) {
  expect_death_detected(ShmRole::kController);
}

TEST(ShmBus, SimReportsKilledControllerWithinTwoHundredFiftyMilliseconds) {
  expect_death_detected(ShmRole::kSim);
}

TEST(ShmBus, CleanlyClosedPeerIsReportedLostImmediately) {
  const std::string name = unique_name("close");
  ShmBus bus({name, ShmRole::kController});
  const pid_t child = spawn([&] {
    ShmBus sim({name, ShmRole::kSim});
    return 0;  // destructor releases the role
  });
  EXPECT_EQ(reap(child), 0);
  const auto t0 = Clock::now();
  EXPECT_EQ(bus.wait_rt(5s), WaitResult::kPeerLost);
  EXPECT_LT(Clock::now() - t0, 100ms);
}

TEST(ShmBus, WaitWithoutPeerTimesOutWithinTimeout) {
  ShmBus bus({unique_name("alone"), ShmRole::kSim});
  EXPECT_EQ(bus.peer_state_rt(), PeerState::kAbsent);
  const auto t0 = Clock::now();
  EXPECT_EQ(bus.wait_rt(30ms), WaitResult::kTimeout);
  const auto dt = Clock::now() - t0;
  EXPECT_GE(dt, 30ms);
  EXPECT_LT(dt, 300ms);
}

TEST(ShmBus, StaleSegmentOfCrashedRunIsReclaimedAndItsFramesDiscarded) {
  const std::string name = unique_name("stale");
  // Run 1: a controller and a sim attach; the controller queues frames; both crash (SIGKILL).
  ReadyPipe ready;
  const pid_t c1 = spawn([&]() -> int {
    ShmBus bus({name, ShmRole::kController});
    Frame f;
    f.can.can_id = 0x80;
    f.can.len = 8;
    for (int i = 0; i < 10; ++i) bus.send_rt(f);
    bus.flush_rt();
    ready.signal();
    for (;;) pause();
  });
  const pid_t s1 = spawn([&]() -> int {
    ShmBus bus({name, ShmRole::kSim});
    bus.flush_rt();
    ready.signal();
    for (;;) pause();
  });
  EXPECT_TRUE(ready.wait(2)) << "run-1 processes did not attach";
  kill(c1, SIGKILL);
  kill(s1, SIGKILL);
  EXPECT_EQ(reap(c1), -SIGKILL);
  EXPECT_EQ(reap(s1), -SIGKILL);
  ASSERT_TRUE(segment_exists(name)) << "a crash leaves the segment behind";

  // Run 2: both roles reattach; nothing of run 1 is delivered; lockstep works.
  // The controller attaches first so that it is the one finding the stale slots.
  ShmBus bus({name, ShmRole::kController});
  EXPECT_TRUE(bus.reclaimed_stale());
  const pid_t sim = spawn([&] { return run_echo_firmware(name, 10); });
  ASSERT_TRUE(bus.wait_for_peer(2000ms));
  const Layout layout = reference_fd_layout();
  std::vector<JointCommand> cmd(layout.joint_count());
  ReplyDecoder decoder(layout, 0);
  std::vector<JointReply> rep(layout.joint_count());
  for (int k = 0; k < 10; ++k) {
    Frame f;
    ASSERT_EQ(encode_command_rt(layout, 0, 0, cmd, f), EncodeStatus::kOk);
    ASSERT_EQ(bus.send_rt(f), TxResult::kOk);
    bus.flush_rt();
    ASSERT_EQ(bus.wait_rt(2s), WaitResult::kReady);
    ASSERT_EQ(bus.receive_rt(f), RxResult::kFrame);
    ASSERT_TRUE(decoder.decode_rt(f, rep).ok());
  }
  EXPECT_EQ(reap(sim), 0) << "the sim decoded only run-2 command frames";
}

TEST(ShmBus, RestartedPeerIsAcceptedWithNewGeneration) {
  const std::string name = unique_name("restart");
  ShmBus bus({name, ShmRole::kController});
  const pid_t s1 = spawn([&] { return run_echo_firmware(name, 1000000); });
  ASSERT_TRUE(bus.wait_for_peer(2000ms));
  const std::uint32_t gen1 = bus.peer_generation();
  kill(s1, SIGKILL);
  EXPECT_EQ(reap(s1), -SIGKILL);
  EXPECT_EQ(bus.wait_rt(2s), WaitResult::kPeerLost);
  const pid_t s2 = spawn([&] { return run_echo_firmware(name, 1); });
  const auto deadline = Clock::now() + 2s;
  while (bus.peer_state_rt() != PeerState::kAlive && Clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(bus.peer_state_rt(), PeerState::kAlive);
  EXPECT_EQ(bus.peer_generation(), gen1 + 1);
  const Layout layout = reference_fd_layout();
  std::vector<JointCommand> cmd(layout.joint_count());
  Frame f;
  ASSERT_EQ(encode_command_rt(layout, 0, 0, cmd, f), EncodeStatus::kOk);
  ASSERT_EQ(bus.send_rt(f), TxResult::kOk);
  bus.flush_rt();
  EXPECT_EQ(bus.wait_rt(2s), WaitResult::kReady);
  EXPECT_EQ(reap(s2), 0);
}

TEST(ShmBus, RoleHeldByALiveProcessIsRefusedWithItsPid) {
  const std::string name = unique_name("held");
  ShmBus bus({name, ShmRole::kController});
  const pid_t child = spawn([&] {
    try {
      ShmBus second({name, ShmRole::kController});
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      return msg.find("held by live pid " + std::to_string(getppid())) != std::string::npos ? 0 : 3;
    }
    return 2;
  });
  EXPECT_EQ(reap(child), 0);
}

TEST(ShmBus, HalfInitialisedSegmentIsRecreated) {
  const std::string name = unique_name("half");
  const int fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, 1 << 20), 0);  // sized but never initialised (creator "crashed")
  close(fd);
  ShmBus bus({name, ShmRole::kSim, 1024, 50ms});
  EXPECT_TRUE(bus.reclaimed_stale());
  EXPECT_EQ(bus.peer_state_rt(), PeerState::kAbsent);
}

TEST(ShmBus, CapacityMismatchWithLivePeerIsRefused) {
  const std::string name = unique_name("cap");
  ShmBus bus({name, ShmRole::kController, 1024});
  EXPECT_THROW(ShmBus({name, ShmRole::kSim, 512}), std::runtime_error);
}

TEST(ShmBus, MalformedNamesAreRefused) {
  EXPECT_THROW(ShmBus({"no_slash", ShmRole::kSim}), std::runtime_error);
  EXPECT_THROW(ShmBus({"/a/b", ShmRole::kSim}), std::runtime_error);
}

TEST(ShmBus, SegmentNameIsDerivedFromRobotAndBusAndValid) {
  EXPECT_EQ(ShmBus::segment_name("dhand0", "arm"), "/mtrf.dhand0.arm");
  EXPECT_EQ(ShmBus::segment_name("a/b", "x y"), "/mtrf.a_b.x_y");
  ShmBus bus({ShmBus::segment_name("test" + std::to_string(getpid()), "f/12"), ShmRole::kSim});
}

TEST(ShmBus, RemoveIfUnusedUnlinksOnlyDeadSegments) {
  const std::string name = unique_name("rm");
  {
    ShmBus bus({name, ShmRole::kSim});
    EXPECT_FALSE(ShmBus::remove_if_unused(name));
  }
  ReadyPipe ready;
  const pid_t c = spawn([&]() -> int {
    ShmBus bus({name, ShmRole::kSim});
    ready.signal();
    for (;;) pause();
  });
  EXPECT_TRUE(ready.wait(1));
  kill(c, SIGKILL);
  reap(c);
  EXPECT_TRUE(ShmBus::remove_if_unused(name));
  EXPECT_FALSE(segment_exists(name));
}

}  // namespace
}  // namespace mtrf::hw
