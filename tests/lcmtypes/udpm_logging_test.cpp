// Monitoring path end to end over real UDP multicast: every message type published on its
// channel is recorded by scripts/lcm-log (lcm-logger) and reads back from the log file intact.
// Runs inside scripts/netns-run (a private network namespace, multicast on lo only); CTest
// registers it that way. Deadline: the whole test stops by itself within 20 s.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "message_factory.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"

extern char** environ;

namespace mtrf::msg {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

bool in_private_netns() {
  return std::getenv("MTRF_IN_NETNS") != nullptr;
}

pid_t spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  return pid;
}

template <class Msg>
void publish(lcm::LCM& lcm, std::string_view name, Msg m,
             std::map<std::string, std::vector<uint8_t>>& sent) {
  const std::string ch = channel("dhand0", name);
  sent[ch] = testing::encode(m);
  lcm.publish(ch, &m);
}

template <class Msg>
void expect_logged(const std::map<std::string, std::vector<uint8_t>>& got, std::string_view name,
                   const std::map<std::string, std::vector<uint8_t>>& sent, const Layout& layout) {
  const std::string ch = channel("dhand0", name);
  auto it = got.find(ch);
  ASSERT_NE(it, got.end()) << ch << " not in the log";
  Msg m;
  const Verdict v = decode_and_validate(it->second.data(), it->second.size(), layout, m);
  EXPECT_TRUE(v) << ch << ": " << v.reason();
  EXPECT_EQ(testing::encode(m), sent.at(ch)) << ch;
}

TEST(UdpmLogging, EveryChannelIsRecordedAndDecodesFromTheLog) {
  if (!in_private_netns())
    GTEST_SKIP() << "not inside scripts/netns-run: refusing to send multicast on the host network";
  const fs::path dir = fs::temp_directory_path() / ("mtrf_lcmlog_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const pid_t logger = spawn({std::string(MTRF_SOURCE_DIR) + "/scripts/lcm-log", dir.string(),
                              std::string("--lcm-url=") + kUrl});
  ASSERT_GT(logger, 0);
  const fs::path log = dir / "lcm.log.00";
  for (auto t0 = std::chrono::steady_clock::now(); !fs::exists(log);) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, 10s) << "lcm-logger did not open " << log;
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);  // logger subscribed

  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good());
  testing::Factory f(21);
  const Layout l = testing::dhand_layout();
  std::map<std::string, std::vector<uint8_t>> sent;
  publish(lcm, kChannelState, f.joint_state(l), sent);
  publish(lcm, kChannelObservation, f.observation(l), sent);
  publish(lcm, kChannelAction, f.action(l), sent);
  publish(lcm, kChannelCommand, f.command(), sent);
  publish(lcm, kChannelControllerStatus, f.controller_status(l), sent);
  publish(lcm, kChannelSafetyEvent, f.safety_event(l), sent);
  publish(lcm, kChannelMocap, f.mocap(), sent);
  publish(lcm, kChannelSimCommand, f.sim_command(l), sent);
  publish(lcm, kChannelTraining, f.training_stats(), sent);
  std::this_thread::sleep_for(500ms);  // > the logger's 100 ms flush interval

  ASSERT_EQ(kill(logger, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(logger, &status, 0), logger);

  lcm::LogFile file(log.string(), "r");
  ASSERT_TRUE(file.good());
  std::map<std::string, std::vector<uint8_t>> got;  // newest payload per channel
  for (const lcm::LogEvent* e = file.readNextEvent(); e != nullptr; e = file.readNextEvent()) {
    const auto* p = static_cast<const uint8_t*>(e->data);
    got[e->channel].assign(p, p + e->datalen);  // readNextEvent reuses its buffer: copy now
  }
  EXPECT_EQ(got.size(), 9U);
  expect_logged<joint_state_t>(got, kChannelState, sent, l);
  expect_logged<observation_t>(got, kChannelObservation, sent, l);
  expect_logged<action_t>(got, kChannelAction, sent, l);
  expect_logged<command_t>(got, kChannelCommand, sent, l);
  expect_logged<controller_status_t>(got, kChannelControllerStatus, sent, l);
  expect_logged<safety_event_t>(got, kChannelSafetyEvent, sent, l);
  expect_logged<mocap_t>(got, kChannelMocap, sent, l);
  expect_logged<sim_command_t>(got, kChannelSimCommand, sent, l);
  expect_logged<training_stats_t>(got, kChannelTraining, sent, l);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mtrf::msg
