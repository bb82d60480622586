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

std::string refusal(const fs::path& path) {
  try {
    AuthKey::load(path.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// A key another user owns (mode 0600 or not) is someone else's secret, or was planted.
TEST_F(AuthKeyFile, RefusesAKeyAnotherUserOwns) {
  write(std::string(48, 's'), 0600);
  const uid_t other = ::geteuid() == 0 ? 1 : 0;
  if (::chown(path_.c_str(), other, static_cast<gid_t>(-1)) != 0)
    GTEST_SKIP() << "cannot give the file to uid " << other << " (not root)";
  const std::string why = refusal(path_);
  EXPECT_NE(why.find("owned by uid " + std::to_string(other)), std::string::npos) << why;
}

TEST_F(AuthKeyFile, RefusesAnOversizedKeyAndADirectory) {
  write(std::string(AuthKey::kMaxKeyBytes + 1, 's'), 0600);
  EXPECT_NE(refusal(path_).find("at most 4096"), std::string::npos) << refusal(path_);
  fs::remove(path_);
  fs::create_directory(path_);
  ::chmod(path_.c_str(), 0700);
  EXPECT_NE(refusal(path_).find("not a regular file"), std::string::npos) << refusal(path_);
  fs::remove(path_);
}

// Keys copied, moved and assigned over keep signing with the secret they hold.
TEST(Auth, KeysCopiedMovedAndAssignedSignAlike) {
  command_t c = make_command(command_t::VERB_RESUME, 9);
  sign(c, kKey);
  AuthKey copy = kKey;
  AuthKey moved = std::move(copy);
  AuthKey assigned = kOtherKey;
  assigned = moved;
  EXPECT_TRUE(verify(c, moved));
  EXPECT_TRUE(verify(c, assigned));
  assigned = AuthKey::disabled();
  EXPECT_FALSE(assigned.enabled());
  EXPECT_TRUE(assigned.secret().empty());
}

}  // namespace
}  // namespace mtrf::msg
