#include "mtrf/sac/crc32.hpp"

#include <cstring>

#include <gtest/gtest.h>

namespace mtrf::sac {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(text, std::strlen(text)), 0xCBF43926u);
  EXPECT_EQ(crc32(text, 0), 0u);
}

TEST(Crc32, IncrementalEqualsOneShot) {
  const char* text = "reset-free multi-task reinforcement learning";
  const auto n = std::strlen(text);
  EXPECT_EQ(crc32(text + 10, n - 10, crc32(text, 10)), crc32(text, n));
}

TEST(Crc32, DetectsASingleBitFlip) {
  unsigned char data[64] = {};
  const auto clean = crc32(data, sizeof data);
  data[17] ^= 0x04;
  EXPECT_NE(crc32(data, sizeof data), clean);
}

}  // namespace
}  // namespace mtrf::sac
