#include "mtrf/msg/auth.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

namespace fs = std::filesystem;

const AuthKey kKey = AuthKey::from_bytes(std::string(32, 'k'));
const AuthKey kOtherKey = AuthKey::from_bytes(std::string(32, 'o'));

TEST(Auth, ASignedActionVerifiesAndAnyChangedFieldBreaksTheTag) {
  testing::Factory f(31);
  action_t a = f.action(testing::dhand_layout());
  sign(a, kKey);
  EXPECT_TRUE(verify(a, kKey));
  EXPECT_FALSE(verify(a, kOtherKey));
  action_t moved = a;
  moved.hand_q_target[2] += 1e-9;
  EXPECT_FALSE(verify(moved, kKey));
  action_t replayed_later = a;
  replayed_later.seq += 1;  // an attacker cannot renumber a captured action
  EXPECT_FALSE(verify(replayed_later, kKey));
  action_t flipped = a;
  flipped.auth_tag[31] ^= 1;
  EXPECT_FALSE(verify(flipped, kKey));
}

TEST(Auth, CommandsAreSignedTheSameWay) {
  command_t c = make_command(command_t::VERB_START_SESSION, 4);
  sign(c, kKey);
  EXPECT_TRUE(verify(c, kKey));
  c.verb = command_t::VERB_ESTOP;
  EXPECT_FALSE(verify(c, kKey));
}

TEST(Auth, ADisabledKeyWritesZeroTagsAndAcceptsAll) {
  command_t c = make_command(command_t::VERB_HOLD, 1);
  std::memset(c.auth_tag, 0xAB, sizeof(c.auth_tag));
  EXPECT_TRUE(verify(c, AuthKey::disabled()));
  sign(c, AuthKey::disabled());
  for (uint8_t b : c.auth_tag) EXPECT_EQ(b, 0);
  EXPECT_FALSE(verify(c, kKey)) << "an untagged command fails a real key";
}

class AuthKeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() / ("mtrf_key_" + std::to_string(::getpid()));
  }
  void TearDown() override { fs::remove(path_); }
  void write(const std::string& bytes, mode_t mode) {
    std::ofstream(path_, std::ios::binary) << bytes;
    ::chmod(path_.c_str(), mode);
  }
  fs::path path_;
};

TEST_F(AuthKeyFile, LoadsAnOwnerOnlyKey) {
  write(std::string(48, 's'), 0600);
  const AuthKey k = AuthKey::load(path_.string());
  EXPECT_TRUE(k.enabled());
  EXPECT_EQ(k.secret().size(), 48U);
}

TEST_F(AuthKeyFile, RefusesAKeyOthersCanRead) {
  write(std::string(48, 's'), 0644);
  try {
    AuthKey::load(path_.string());
    FAIL() << "accepted a world-readable key";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mode 0644: must be 0600"), std::string::npos) << e.what();
  }
}

TEST_F(AuthKeyFile, RefusesAShortOrMissingKey) {
  write("short", 0600);
  EXPECT_THROW(AuthKey::load(path_.string()), std::runtime_error);
  fs::remove(path_);
  EXPECT_THROW(AuthKey::load(path_.string()), std::runtime_error);
}

}  // namespace
}  // namespace mtrf::msg
