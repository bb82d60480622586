// Encode + decode time of one full control cycle of the docs/design.md §7 reference layout (23 joints,
// three CAN FD buses, one 64-byte command and one 64-byte reply frame per bus).
#include <vector>

#include <benchmark/benchmark.h>

#include "mtrf/hw/codec.hpp"
#include "mtrf/hw/reference_layout.hpp"

namespace {

using namespace mtrf::hw;

struct State {
  Layout layout = reference_fd_layout();
  std::vector<JointCommand> cmd = std::vector<JointCommand>(layout.joint_count());
  std::vector<JointCommand> fw_cmd = std::vector<JointCommand>(layout.joint_count());
  std::vector<JointReply> fw_rep = std::vector<JointReply>(layout.joint_count());
  std::vector<JointReply> rep = std::vector<JointReply>(layout.joint_count());
  std::vector<ReplyDecoder> decoders;
  State() {
    for (std::size_t b = 0; b < layout.buses.size(); ++b) decoders.emplace_back(layout, b);
    for (std::size_t j = 0; j < cmd.size(); ++j) {
      cmd[j] = {0.01 * static_cast<double>(j), 0.1, 5.0, 0.1, 0.2};
      fw_rep[j] = {0.02, 0.3, 0.1, 35.0, 0, 0};
    }
  }
};

// Controller side only: encode every command frame, decode every reply frame.
void BM_ControllerCycle23Joints(benchmark::State& st) {
  State s;
  std::vector<Frame> replies;
  for (std::size_t b = 0; b < s.layout.buses.size(); ++b) {
    Frame f;
    encode_reply_rt(s.layout, b, 0, s.fw_rep, f);
    replies.push_back(f);
  }
  std::uint8_t counter = 0;
  for (auto _ : st) {
    for (std::size_t b = 0; b < s.layout.buses.size(); ++b) {
      for (std::size_t g = 0; g < s.layout.buses[b].groups.size(); ++g) {
        Frame f;
        benchmark::DoNotOptimize(encode_command_rt(s.layout, b, g, s.cmd, f));
        benchmark::DoNotOptimize(f);
      }
      s.decoders[b].reset_counters_rt();  // replay the same reply frame each iteration
      benchmark::DoNotOptimize(s.decoders[b].decode_rt(replies[b], s.rep));
    }
    ++counter;
  }
  st.counters["joints"] = static_cast<double>(s.layout.joint_count());
}
BENCHMARK(BM_ControllerCycle23Joints);

// Both ends: controller encode -> firmware decode -> firmware encode -> controller decode.
void BM_FullCycleEncodeDecode23Joints(benchmark::State& st) {
  State s;
  std::uint8_t counter = 0;
  for (auto _ : st) {
    for (std::size_t b = 0; b < s.layout.buses.size(); ++b) {
      for (std::size_t g = 0; g < s.layout.buses[b].groups.size(); ++g) {
        Frame f;
        encode_command_rt(s.layout, b, g, s.cmd, f);
        decode_command_rt(s.layout, b, f, s.fw_cmd);
        for (std::uint16_t j : s.layout.buses[b].groups[g].joints) s.fw_rep[j].counter = counter;
        Frame r;
        encode_reply_rt(s.layout, b, g, s.fw_rep, r);
        benchmark::DoNotOptimize(s.decoders[b].decode_rt(r, s.rep));
      }
    }
    ++counter;
    benchmark::ClobberMemory();
  }
  st.counters["joints"] = static_cast<double>(s.layout.joint_count());
}
BENCHMARK(BM_FullCycleEncodeDecode23Joints);

}  // namespace

BENCHMARK_MAIN();
