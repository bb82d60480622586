// Specifies hw/src/capture_tap.cpp: RT-side recording, bounded drop, time-ordered drain.
#include "mtrf/hw/capture_tap.hpp"

#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

namespace mtrf::hw {
namespace {

Frame at(std::uint32_t id, std::int64_t t) {
  Frame f;
  f.can.can_id = id;
  f.can.len = 1;
  f.can.data[0] = static_cast<std::uint8_t>(id);
  f.timestamp_ns = t;
  return f;
}

TEST(CaptureTap, DrainWritesFramesOfAllBusesOldestFirst) {
  CaptureTap tap({"can0", "can1"}, 8);
  ASSERT_TRUE(tap.record_rt(0, at(0x101, 3'000)));
  ASSERT_TRUE(tap.record_rt(1, at(0x102, 1'000)));
  ASSERT_TRUE(tap.record_rt(0, at(0x103, 2'000)));
  const std::string path =
      std::string(MTRF_BINARY_DIR) + "/hw_capture_tap_test_" + std::to_string(getpid()) + ".log";
  {
    CaptureWriter w(path);
    EXPECT_EQ(tap.drain(w), 3u);
    EXPECT_EQ(tap.drain(w), 0u);
  }
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::remove(path.c_str());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "(0.000001) can1 102#02");
  EXPECT_EQ(lines[1], "(0.000002) can0 103#03");
  EXPECT_EQ(lines[2], "(0.000003) can0 101#01");
}

TEST(CaptureTap, FullRingDropsAndCountsInsteadOfBlocking) {
  CaptureTap tap({"can0"}, 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(tap.record_rt(0, at(1, i + 1)));
  EXPECT_FALSE(tap.record_rt(0, at(1, 9)));
  EXPECT_FALSE(tap.record_rt(7, at(1, 9)));  // no such bus
  EXPECT_EQ(tap.dropped(), 2u);
}

}  // namespace
}  // namespace mtrf::hw
