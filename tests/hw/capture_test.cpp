// Specifies hw/src/capture.cpp: candump log lines, checked against can-utils' log2asc.
#include "mtrf/hw/capture.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

namespace mtrf::hw {
namespace {

Frame make(std::uint32_t id, std::uint8_t len, bool fd, std::int64_t t_ns) {
  Frame f;
  f.can.can_id = id;
  f.can.len = len;
  f.can.flags = fd ? CANFD_FDF | CANFD_BRS : 0;
  for (std::uint8_t i = 0; i < len; ++i) f.can.data[i] = static_cast<std::uint8_t>(0x10 + i);
  f.timestamp_ns = t_ns;
  return f;
}

std::string line(const Frame& f, const char* iface) {
  std::array<char, kCandumpLineMax> buf{};
  const std::size_t n = format_candump_line_rt(f, iface, buf);
  return std::string(buf.data(), n);
}

TEST(Capture, LinesFollowTheCandumpLogFormat) {
  const std::int64_t t = 1'700'000'000'123'456'789;
  EXPECT_EQ(line(make(0x123, 4, false, t), "can0"), "(1700000000.123456) can0 123#10111213\n");
  EXPECT_EQ(line(make(0x080, 12, true, t), "can1"),
            "(1700000000.123456) can1 080##1101112131415161718191A1B\n");
  EXPECT_EQ(line(make(0x12345678 | CAN_EFF_FLAG, 1, false, t), "vcan0"),
            "(1700000000.123456) vcan0 12345678#10\n");
  EXPECT_EQ(line(make(0x7, 0, false, 5'000), "can0"), "(0.000005) can0 007#\n");
}

TEST(Capture, TooSmallBufferOrLongInterfaceWritesNothing) {
  std::array<char, 10> small{};
  EXPECT_EQ(format_candump_line_rt(make(1, 8, false, 0), "can0", small), 0u);
  std::array<char, kCandumpLineMax> buf{};
  EXPECT_EQ(format_candump_line_rt(make(1, 8, false, 0), "an_interface_name_too_long", buf), 0u);
}

TEST(Capture, FullSixtyFourByteFdLineFitsTheBuffer) {
  const std::string l = line(make(0x7ff, 64, true, 1'700'000'000'000'000'000), "fingers34");
  ASSERT_FALSE(l.empty());
  EXPECT_LT(l.size(), kCandumpLineMax);
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  pclose(p);
  return out;
}

TEST(Capture, Log2ascFromCanUtilsReadsTheCaptureFile) {
  const char* tool = "/usr/bin/log2asc";
  if (access(tool, X_OK) != 0) GTEST_SKIP() << tool << " not found: install can-utils";
  const std::string path =
      std::string(MTRF_BINARY_DIR) + "/hw_capture_test_" + std::to_string(getpid()) + ".log";
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  {
    CaptureWriter w(path);
    w.write(make(0x080, 64, true, t0), "can0");
    w.write(make(0x180, 64, true, t0 + 1'000'000), "can0");
    w.write(make(0x101, 8, false, t0 + 2'000'000), "can1");
    w.write(make(0x1abcdef0 | CAN_EFF_FLAG, 2, false, t0 + 3'000'000), "can1");
    EXPECT_EQ(w.frames_written(), 4u);
  }
  const std::string asc = run(std::string(tool) + " -I " + path + " can0 can1 2>&1");
  std::remove(path.c_str());
  // Parse the event lines: ASC lists CAN FD frames as "CANFD <ch> Rx <id> ... <dlc> <len> <data>".
  std::istringstream in(asc);
  std::string l;
  std::vector<std::string> events;
  while (std::getline(in, l)) {
    if (l.find(" Rx ") != std::string::npos) events.push_back(l);
  }
  ASSERT_EQ(events.size(), 4u) << asc;
  EXPECT_NE(events[0].find("CANFD"), std::string::npos) << events[0];
  EXPECT_NE(events[0].find(" 80 "), std::string::npos) << events[0];
  EXPECT_NE(events[0].find(" 64 10 11 12"), std::string::npos) << events[0];
  EXPECT_NE(events[0].find(" 4F "), std::string::npos) << events[0];  // last data byte
  EXPECT_NE(events[1].find(" 180 "), std::string::npos) << events[1];
  EXPECT_NE(events[1].find("0.001000"), std::string::npos) << events[1];
  EXPECT_EQ(events[2].find("CANFD"), std::string::npos) << events[2];
  EXPECT_NE(events[2].find("2  101"), std::string::npos) << events[2];  // channel 2 = can1
  EXPECT_NE(events[2].find("d 8 10 11 12 13 14 15 16 17"), std::string::npos) << events[2];
  EXPECT_NE(events[3].find("1ABCDEF0x"), std::string::npos) << events[3];
}

}  // namespace
}  // namespace mtrf::hw
