// ShmBus between two processes (fork): prints one JSON object per line.
//   {"bench":"shm_bus_roundtrip", ...}   lockstep ping-pong, 1 frame each way: per-frame latency
//   {"bench":"shm_bus_cycle", ...}       lockstep cycle of the reference layout's bus: 1 x 64-byte
//                                        command + 1 reply, cycles/s
//   {"bench":"shm_bus_stream", ...}      free-running one-way stream, frames/s
// Usage: mtrf_bench_shm_bus [--round-trips N] [--frames N]   (defaults finish in ~2 s)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sched.h>
#include <signal.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "mtrf/hw/shm_bus.hpp"

#include "../common/percentile.hpp"

namespace {

using namespace mtrf::hw;
using namespace std::chrono_literals;

std::string name(const char* tag) {
  return "/mtrf_bench_" + std::to_string(getpid()) + "_" + tag;
}

Frame frame(std::uint8_t len, bool fd) {
  Frame f;
  f.can.can_id = 0x080;
  f.can.len = len;
  f.can.flags = fd ? CANFD_FDF | CANFD_BRS : 0;
  return f;
}

// Child: answers every batch with the same number of frames (echo), until the peer leaves.
int echo(const std::string& n) {
  ShmBus bus({n, ShmRole::kSim});
  for (;;) {
    const WaitResult w = bus.wait_rt(5s);
    if (w != WaitResult::kReady) return w == WaitResult::kPeerLost ? 0 : 2;
    Frame f;
    while (bus.receive_rt(f) == RxResult::kFrame) bus.send_rt(f);
    bus.flush_rt();
  }
}

using mtrf::bench::percentile;

void lockstep(const char* bench, std::uint8_t len, long round_trips) {
  const std::string n = name(bench);
  const pid_t child = fork();
  if (child == 0) _exit(echo(n));
  {
    ShmBus bus({n, ShmRole::kController});
    if (!bus.wait_for_peer(2000ms)) {
      std::fprintf(stderr, "peer did not attach\n");
      std::exit(1);
    }
    std::vector<double> rtt_us;
    rtt_us.reserve(static_cast<std::size_t>(round_trips));
    Frame f = frame(len, true);
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < round_trips; ++k) {
      const std::int64_t s = monotonic_now_ns();
      bus.send_rt(f);
      bus.flush_rt();
      if (bus.wait_rt(1s) != WaitResult::kReady) {
        std::fprintf(stderr, "timeout at round trip %ld\n", k);
        break;
      }
      while (bus.receive_rt(f) != RxResult::kFrame) {
      }
      rtt_us.push_back(static_cast<double>(monotonic_now_ns() - s) / 1e3);
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double p50 = percentile(rtt_us, 0.50), p99 = percentile(rtt_us, 0.99);
    std::printf(
        "{\"bench\":\"%s\",\"payload_bytes\":%u,\"round_trips\":%zu,\"round_trips_per_s\":%.0f,"
        "\"frames_per_s\":%.0f,\"rtt_us_p50\":%.2f,\"rtt_us_p99\":%.2f,\"rtt_us_max\":%.2f,"
        "\"one_way_latency_us_p50\":%.2f}\n",
        bench, len, rtt_us.size(), static_cast<double>(rtt_us.size()) / secs,
        2.0 * static_cast<double>(rtt_us.size()) / secs, p50, p99, rtt_us.back(), p50 / 2.0);
  }
  int st = 0;
  waitpid(child, &st, 0);
}

void stream(long frames) {
  const std::string n = name("stream");
  const pid_t child = fork();
  if (child == 0) {
    ShmBus bus({n, ShmRole::kSim, 4096});
    if (!bus.wait_for_peer(2000ms)) _exit(2);
    Frame f = frame(64, true);
    for (long i = 0; i < frames;) {
      std::memcpy(f.can.data, &i, sizeof i);
      if (bus.send_rt(f) == TxResult::kOk) {
        ++i;
      } else {
        sched_yield();
      }
    }
    bus.wait_rt(5s);
    _exit(0);
  }
  ShmBus bus({n, ShmRole::kController, 4096});
  if (!bus.wait_for_peer(2000ms)) std::exit(1);
  long got = 0, out_of_order = 0;
  Frame f;
  const auto t0 = std::chrono::steady_clock::now();
  while (got < frames) {
    if (bus.receive_rt(f) == RxResult::kFrame) {
      long seq = 0;
      std::memcpy(&seq, f.can.data, sizeof seq);
      if (seq != got) ++out_of_order;
      ++got;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bus.flush_rt();
  int st = 0;
  waitpid(child, &st, 0);
  std::printf(
      "{\"bench\":\"shm_bus_stream\",\"payload_bytes\":64,\"frames\":%ld,\"frames_per_s\":%.0f,"
      "\"ns_per_frame\":%.1f,\"out_of_order\":%ld}\n",
      got, static_cast<double>(got) / secs, secs * 1e9 / static_cast<double>(got), out_of_order);
}

}  // namespace

int main(int argc, char** argv) {
  long round_trips = 20000, frames = 2000000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--round-trips") == 0 && i + 1 < argc) {
      round_trips = std::atol(argv[++i]);
    } else if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frames = std::atol(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--round-trips N] [--frames N]\n", argv[0]);
      return 2;
    }
  }
  lockstep("shm_bus_roundtrip", 8, round_trips);
  lockstep("shm_bus_cycle", 64, round_trips);
  stream(frames);
  return 0;
}
