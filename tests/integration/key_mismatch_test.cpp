// A host whose key the controller does not accept learns so within a second, and says why.
//
// Fault: rt_controller (lockstep, authentication on, key A) and a host (RobotEnv) that signs
// with key B, or sends unsigned (--no-auth). Expected reaction: start_session throws RobotError
// Auth naming "wrong key?" within 1 s of the first start_session (half a second of it is the
// host's own patience), the controller never leaves IDLE; the host with key A starts its
// session (the diagnosis is not raised against a right key).

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "host_fixture.hpp"
#include "mtrf/host/robot_env.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path write_key(const std::string& name, char fill) {
  const fs::path p = fs::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  std::ofstream(p, std::ios::binary) << std::string(48, fill);
  ::chmod(p.c_str(), 0600);
  return p;
}

host::RobotEnvConfig config(const robot::Description& d, msg::AuthKey key) {
  host::RobotEnvConfig c;
  c.robot_id = d.id;
  c.lcm_url = testing::kUrl;
  c.key = std::move(key);
  c.timeout = 20s;
  return c;
}

// Seconds from the first start_session to the RobotError Auth, and its message; {-1, ""} when
// the session started instead.
std::pair<double, std::string> diagnosis(const robot::Description& d, msg::AuthKey key) {
  host::RobotEnv env(robot::to_message_layout(d), config(d, std::move(key)));
  env.wait_until(
      [&] { return env.status() && env.status()->mode == controller_status_t::MODE_IDLE; }, "IDLE");
  const auto t0 = std::chrono::steady_clock::now();
  try {
    env.start_session(msg::utime_now() / 1'000'000);
  } catch (const host::RobotError& e) {
    EXPECT_EQ(e.kind(), host::RobotError::Kind::Auth) << e.what();
    EXPECT_EQ(env.status()->mode, controller_status_t::MODE_IDLE);
    return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), e.what()};
  }
  return {-1.0, ""};
}

TEST(KeyMismatch, TheHostSaysWrongKeyWithinASecondAndARightKeyStillStarts) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const std::string root = MTRF_SOURCE_DIR;
  const robot::Description d = robot::load_description(root + "/config/robots/pincer_arm.yaml");
  const fs::path key_a = write_key("mtrf_key_a", 'a'), key_b = write_key("mtrf_key_b", 'b');
  testing::Process sim(
      {MTRF_SIM_BRIDGE, "--robot", d.source_path, "--scene",
       root + "/models/scenes/pincer_arm_drawer.xml", "--lockstep", "--lcm-url", testing::kUrl},
      testing::log_path("key_sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", d.source_path, "--bus", "shm", "--lockstep",
                         "--auth-key", key_a.string(), "--lcm-url", testing::kUrl},
                        testing::log_path("key_ctrl"));

  const auto [wrong_s, wrong] = diagnosis(d, msg::AuthKey::load(key_b.string()));
  EXPECT_GE(wrong_s, 0.0) << "a host with another key started a session";
  EXPECT_LT(wrong_s, 1.0);
  EXPECT_NE(wrong.find("wrong key?"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("signs with its key"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("authentication on"), std::string::npos) << wrong;

  const auto [unsigned_s, unsigned_why] = diagnosis(d, msg::AuthKey::disabled());
  EXPECT_GE(unsigned_s, 0.0) << "an unsigned host started a session";
  EXPECT_LT(unsigned_s, 1.0);
  EXPECT_NE(unsigned_why.find("--no-auth"), std::string::npos) << unsigned_why;

  const auto [right_s, right] = diagnosis(d, msg::AuthKey::load(key_a.string()));
  EXPECT_LT(right_s, 0.0) << "the right key was diagnosed as wrong: " << right;
  fs::remove(key_a);
  fs::remove(key_b);
}

}  // namespace
}  // namespace mtrf
