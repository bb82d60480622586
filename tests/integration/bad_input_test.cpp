// Live bad-input test (issue 8): sim_bridge (valve scene) and rt_controller in REALTIME mode (the
// honest test of deadlines: the RT thread at SCHED_FIFO 80, the sim at 70), authentication ON with
// a 0600 key file, the controller RUNNING a session of this test's host, which keeps it alive with
// valid actions that move nothing (enable_mask 0). Over real UDP multicast (scripts/netns-run) the
// test sends 5000 bad ACTION and COMMAND datagrams: random bytes, truncations, trailing bytes,
// forged and oversized arrays, NaN/Inf, non-unit quaternions, unknown verbs and mask bits,
// untagged, wrongly tagged, tagged with another key, altered after signing, wrong and old
// sessions, replayed and decreasing seq, and actions before any session. Every bad action carries
// hand targets 0.5 rad away from the held ones with every group enabled, every bad command is a
// verb that would change the mode (hold, estop, shutdown): one that got through would show.
//
// Asserted: every datagram is counted in controller_status_t under exactly the reason its kind
// maps to (the gate checks shape/validation, then the tag, then session, then seq); no joint moves
// more than kNoMotionRad from where it was held; the controller stays RUNNING with no fault bit
// and runs its 1 kHz cycle with few overruns (the timing watchdogs are widened for this VM:
// robot_file.hpp's robot_file_with_wide_timing says why).
//
// Pacing: ACTION's LCM queue holds one message (latest value wins, comms.hpp), so a burst would
// be dropped by LCM before the gate sees it, and not counted. The test therefore sends one bad
// action and kCommandsPerRound bad commands (COMMAND's queue holds 16), then waits for the
// CTRL_STATUS that counts them before the next round: every datagram reaches the gate and the
// counts can be compared exactly.
//
// Then the documented behaviour for a well-formed target outside the range: accepted (not
// counted), clamped to the soft range (hard limit less soft_margin_rad), the joint goes there and
// no further.

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <sched.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "host_fixture.hpp"
#include "mtrf/msg/auth.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"
#include "robot_file.hpp"

namespace mtrf {
namespace {

using namespace std::chrono_literals;
using testing::kUrl;
using testing::log_path;
using C = controller_status_t;
using Bytes = std::vector<uint8_t>;
using Clock = std::chrono::steady_clock;

// Largest excursion of any joint from its held position while the bad traffic runs. The held
// joints sit still under PD against gravity and contact; what moves them is the encoder's
// quantization (docs/can_protocol.md) and the PD's small limit cycle: measured up to ~1e-4 rad
// here. 5 mrad is far below what one accepted bad action (0.5 rad targets) would do within a
// status period.
constexpr double kNoMotionRad = 5e-3;
constexpr int kBadActions = 1200;
constexpr int kCommandsPerRound = 3;
constexpr int kNoSessionActions = 200;  // sent in IDLE, before the session starts
constexpr int64_t kSession = 5;         // so that sessions 1..4 are old

template <class Msg>
Bytes encode(const Msg& m) {
  Bytes b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// A temporary directory with a 0600 key file (and, for the refusal test, one others can read).
struct KeyDir {
  std::filesystem::path dir;
  std::string secret;
  KeyDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "mtrf_keyXXXXXX").string();
    dir = mkdtemp(tmpl.data());
    std::mt19937 rng(static_cast<uint32_t>(getpid()));
    for (int i = 0; i < 32; ++i) secret += static_cast<char>(rng() & 0xff);
  }
  ~KeyDir() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, mode_t mode) const {
    const std::string p = (dir / name).string();
    std::ofstream(p, std::ios::binary) << secret;
    chmod(p.c_str(), mode);
    return p;
  }
};

// The host side: raw datagrams out, CTRL_STATUS / STATE / OBS / SAFETY_EVENT in.
class Host {
 public:
  explicit Host(const robot::Description& d)
      : d_(d), layout_(robot::to_message_layout(d)), lcm_(kUrl) {
    lcm_.subscribe(msg::channel(d.id, msg::kChannelControllerStatus), &Host::on_status, this)
        ->setQueueCapacity(100);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelState), &Host::on_state, this)
        ->setQueueCapacity(100);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelObservation), &Host::on_obs, this);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelSafetyEvent), &Host::on_event, this)
        ->setQueueCapacity(100);
  }
  bool good() { return lcm_.good(); }
  void send(std::string_view channel, const Bytes& b) {
    lcm_.publish(msg::channel(d_.id, channel), b.data(), static_cast<unsigned>(b.size()));
  }
  template <class Pred>
  bool spin_until(Pred pred, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (!pred()) {
      if (Clock::now() > until) return false;
      lcm_.handleTimeout(5);
    }
    return true;
  }
  // Status statistics over every status since reset_watch().
  void reset_watch() {
    worst_mode_change = -1;
    fault_bits_seen = 0;
    max_period_us = max_latency_us = max_compute_us = 0;
    worst_excursion_rad = 0;
    worst_joint = -1;
  }

  std::optional<C> status;
  int64_t statuses = 0;
  std::optional<observation_t> obs;
  std::vector<double> q;  // newest measured positions
  // Watch: held positions to compare every STATE with (empty: not watching).
  std::vector<double> held;
  double worst_excursion_rad = 0;
  int worst_joint = -1;
  int worst_mode_change = -1;  // a mode other than RUNNING seen while watching
  int64_t fault_bits_seen = 0;
  float max_period_us = 0, max_latency_us = 0, max_compute_us = 0;
  bool watching = false;
  std::vector<std::string> events;

 private:
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    C s;
    if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_,
                                  s))
      return;
    status = s;
    ++statuses;
    if (!watching) return;
    if (s.mode != C::MODE_RUNNING) worst_mode_change = s.mode;
    fault_bits_seen |= s.fault_bits;
    max_period_us = std::max(max_period_us, s.period_max_us);
    max_latency_us = std::max(max_latency_us, s.wakeup_latency_max_us);
    max_compute_us = std::max(max_compute_us, s.compute_max_us);
  }
  void on_state(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    joint_state_t s;
    if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_,
                                  s))
      return;
    q = s.q;
    if (!watching || held.size() != q.size()) return;
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double e = std::abs(q[j] - held[j]);
      if (e > worst_excursion_rad) {
        worst_excursion_rad = e;
        worst_joint = static_cast<int>(j);
      }
    }
  }
  void on_obs(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    observation_t o;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, o))
      obs = o;
  }
  void on_event(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    safety_event_t e;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, e))
      events.push_back(e.detail);
  }
  const robot::Description& d_;
  msg::Layout layout_;
  lcm::LCM lcm_;
};

// What one bad datagram is and the reason the controller must count it under.
struct Bad {
  Bytes bytes;
  int reason;  // C::REJECT_*
  const char* kind;
};

// Makes the bad datagrams. Seeded: the same run sends the same traffic.
class BadTraffic {
 public:
  BadTraffic(const robot::Description& d, const msg::AuthKey& key)
      : d_(d),
        layout_(robot::to_message_layout(d)),
        key_(key),
        other_key_(msg::AuthKey::from_bytes(std::string(32, 'x'))),
        rng_(2024) {
    for (int h : d.hand_joints())
      hand_home_.push_back(d.joints[static_cast<std::size_t>(h)].home_rad);
  }

  int64_t uniform(int64_t lo, int64_t hi) {
    return std::uniform_int_distribution<int64_t>(lo, hi)(rng_);
  }
  Bytes random_bytes() {
    Bytes b(static_cast<std::size_t>(uniform(0, 400)));
    for (auto& x : b) x = static_cast<uint8_t>(uniform(0, 255));
    return b;
  }

  // A well-formed, correctly signed action that would move every hand joint by 0.5 rad.
  action_t moving_action(int64_t session, int64_t seq) {
    action_t a = msg::make_action(layout_);
    a.utime = msg::utime_now();
    a.seq = seq;
    a.session_id = session;
    a.obs_step = 0;
    for (std::size_t h = 0; h < hand_home_.size(); ++h) a.hand_q_target[h] = hand_home_[h] + 0.5;
    a.ee_pos_target[0] = 0.6;
    a.ee_pos_target[2] = 0.3;
    a.ee_quat_target[0] = 1.0;
    a.enable_mask = (1 << d_.action_groups.size()) - 1;
    msg::sign(a, key_);
    return a;
  }
  command_t signed_command(int8_t verb, int64_t session, int64_t seq) {
    command_t c = msg::make_command(verb, session);
    c.utime = msg::utime_now();
    c.seq = seq;
    msg::sign(c, key_);
    return c;
  }

  // `last_valid_seq`: the newest accepted action seq of the running session; `valid_bytes`: the
  // encoding of that action (for exact replays).
  Bad bad_action(int64_t running, int64_t last_valid_seq, const Bytes& valid_bytes) {
    const int64_t fresh = 1'000'000 + uniform(0, 1'000'000);  // above any accepted seq
    switch (uniform(0, 16)) {
      case 0: return {random_bytes(), C::REJECT_MALFORMED, "random bytes"};
      case 1: {
        Bytes b = encode(moving_action(running, fresh));
        b.resize(static_cast<std::size_t>(uniform(0, static_cast<int64_t>(b.size()) - 1)));
        return {b, C::REJECT_MALFORMED, "truncated"};
      }
      case 2: {
        Bytes b = encode(moving_action(running, fresh));
        b.push_back(0);
        return {b, C::REJECT_MALFORMED, "trailing byte"};
      }
      case 3: {  // forged n_hand (offset: fingerprint 8, utime, seq, session, obs_step 8 each,
                 // task_id 4 = 44), bytes left as they were
        Bytes b = encode(moving_action(running, fresh));
        const int32_t forged[] = {-1,
                                  std::numeric_limits<int32_t>::min(),
                                  std::numeric_limits<int32_t>::max(),
                                  1 << 30,
                                  1025,
                                  17,
                                  15};
        const auto v = static_cast<uint32_t>(forged[uniform(0, 6)]);
        for (int k = 0; k < 4; ++k)
          b[44 + static_cast<std::size_t>(k)] = static_cast<uint8_t>(v >> (24 - 8 * k));
        return {b, C::REJECT_MALFORMED, "forged n_hand"};
      }
      case 4: {  // oversized but consistent arrays, signed
        action_t a = moving_action(running, fresh);
        const int32_t n = uniform(0, 1) != 0 ? 1024 : 17;
        a.n_hand = n;
        a.hand_q_target.assign(static_cast<std::size_t>(n), 0.5);
        msg::sign(a, key_);
        return {encode(a), C::REJECT_MALFORMED, "oversized hand array"};
      }
      case 5: {  // NaN / Inf in a target, signed
        action_t a = moving_action(running, fresh);
        const double bad[] = {std::nan(""), HUGE_VAL, -HUGE_VAL};
        const double x = bad[uniform(0, 2)];
        const int64_t where = uniform(0, 22);
        if (where < 16) {
          a.hand_q_target[static_cast<std::size_t>(where)] = x;
        } else if (where < 19) {
          a.ee_pos_target[where - 16] = x;
        } else {
          a.ee_quat_target[where - 19] = x;
        }
        msg::sign(a, key_);
        return {encode(a), C::REJECT_MALFORMED, "non-finite target"};
      }
      case 6: {  // invalid values, signed
        action_t a = moving_action(running, fresh);
        switch (uniform(0, 4)) {
          case 0: a.ee_quat_target[0] = 2.0; break;  // not unit
          case 1: a.enable_mask = 1 << d_.action_groups.size(); break;
          case 2: a.task_id = -1; break;
          case 3: a.seq = -fresh; break;
          default: a.session_id = 0; break;
        }
        msg::sign(a, key_);
        return {encode(a), C::REJECT_MALFORMED, "invalid value"};
      }
      case 7: {
        action_t a = moving_action(running, fresh);
        std::memset(a.auth_tag, 0, sizeof a.auth_tag);
        return {encode(a), C::REJECT_BAD_AUTH, "untagged"};
      }
      case 8: {
        action_t a = moving_action(running, fresh);
        for (auto& x : a.auth_tag) x = static_cast<uint8_t>(uniform(0, 255));
        return {encode(a), C::REJECT_BAD_AUTH, "random tag"};
      }
      case 9: {
        action_t a = moving_action(running, fresh);
        msg::sign(a, other_key_);
        return {encode(a), C::REJECT_BAD_AUTH, "another key's tag"};
      }
      case 10: {
        action_t a = moving_action(running, fresh);
        a.hand_q_target[3] += 0.1;  // altered after signing
        return {encode(a), C::REJECT_BAD_AUTH, "altered after signing"};
      }
      case 11: {
        action_t a = moving_action(running, fresh);
        a.auth_tag[uniform(0, 31)] ^= static_cast<uint8_t>(1U << uniform(0, 7));
        return {encode(a), C::REJECT_BAD_AUTH, "one tag bit flipped"};
      }
      case 12:
      case 13: {
        const int64_t other =
            uniform(0, 1) != 0 ? uniform(1, running - 1) : running + uniform(1, 9);
        return {encode(moving_action(other, fresh)), C::REJECT_WRONG_SESSION, "wrong session"};
      }
      case 14: return {valid_bytes, C::REJECT_REPLAYED, "exact replay"};
      default:
        return {encode(moving_action(running, uniform(0, last_valid_seq))), C::REJECT_REPLAYED,
                "old or equal seq"};
    }
  }

  // `last_seq`: the newest accepted command seq of the running session; `start_bytes`: that
  // start_session command's encoding.
  Bad bad_command(int64_t running, int64_t last_seq, const Bytes& start_bytes) {
    const int64_t fresh = 1'000'000 + uniform(0, 1'000'000);
    const int8_t verbs[] = {command_t::VERB_HOLD, command_t::VERB_ESTOP, command_t::VERB_SHUTDOWN};
    const int8_t verb = verbs[uniform(0, 2)];
    switch (uniform(0, 13)) {
      case 0: return {random_bytes(), C::REJECT_MALFORMED, "random bytes"};
      case 1: {
        Bytes b = encode(signed_command(verb, running, fresh));
        b.resize(static_cast<std::size_t>(uniform(0, static_cast<int64_t>(b.size()) - 1)));
        return {b, C::REJECT_MALFORMED, "truncated"};
      }
      case 2: {
        Bytes b = encode(signed_command(verb, running, fresh));
        b.resize(b.size() + static_cast<std::size_t>(uniform(1, 64)));
        return {b, C::REJECT_MALFORMED, "trailing bytes"};
      }
      case 3: {
        const int8_t unknown[] = {0, 7, 8, 100, 127, -1, -128};
        return {encode(signed_command(unknown[uniform(0, 6)], running, fresh)), C::REJECT_MALFORMED,
                "unknown verb"};
      }
      case 4: {
        command_t c = signed_command(verb, running, fresh);
        if (uniform(0, 1) != 0) {
          c.seq = -1;
        } else {
          c.utime = -5;
        }
        msg::sign(c, key_);
        return {encode(c), C::REJECT_MALFORMED, "negative seq or utime"};
      }
      case 5:
        return {encode(signed_command(command_t::VERB_START_SESSION, 0, fresh)),
                C::REJECT_MALFORMED, "start_session without an id"};
      case 6: {
        command_t c = signed_command(verb, running, fresh);
        std::memset(c.auth_tag, 0, sizeof c.auth_tag);
        return {encode(c), C::REJECT_BAD_AUTH, "untagged"};
      }
      case 7: {
        command_t c = signed_command(verb, uniform(0, 1) != 0 ? 0 : running, fresh);
        for (auto& x : c.auth_tag) x = static_cast<uint8_t>(uniform(0, 255));
        return {encode(c), C::REJECT_BAD_AUTH, "random tag"};
      }
      case 8: {
        command_t c = msg::make_command(verb, running);
        c.utime = msg::utime_now();
        c.seq = fresh;
        msg::sign(c, other_key_);
        return {encode(c), C::REJECT_BAD_AUTH, "another key's tag"};
      }
      case 9: {
        command_t c = signed_command(command_t::VERB_RESUME, running, fresh);
        c.verb = command_t::VERB_ESTOP;  // altered after signing
        return {encode(c), C::REJECT_BAD_AUTH, "altered after signing"};
      }
      case 10:
      case 11:
        return {encode(signed_command(verb, uniform(1, running - 1), fresh)),
                C::REJECT_WRONG_SESSION, "old session"};
      case 12: return {start_bytes, C::REJECT_REPLAYED, "exact replay of start_session"};
      default:
        return {encode(signed_command(verb, running, uniform(0, last_seq))), C::REJECT_REPLAYED,
                "old or equal seq"};
    }
  }

 private:
  const robot::Description& d_;
  msg::Layout layout_;
  msg::AuthKey key_;
  msg::AuthKey other_key_;
  std::mt19937 rng_;
  std::vector<double> hand_home_;
};

int64_t total(const int64_t (&c)[5]) {
  int64_t n = 0;
  for (int64_t x : c) n += x;
  return n;
}

bool in_netns() {
  return std::getenv("MTRF_IN_NETNS") != nullptr;
}

std::string counts(const int64_t (&c)[5]) {
  std::string s;
  const char* names[] = {"malformed", "bad_auth", "wrong_session", "replayed", "no_session"};
  for (int k = 0; k < 5; ++k)
    s += std::string(k ? ", " : "") + names[k] + " " + std::to_string(c[k]);
  return s;
}

TEST(BadInput, ThousandsOfBadDatagramsAreRejectedByReasonNothingMovesNoDeadlineIsMissed) {
  if (!in_netns()) GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  const std::string root = MTRF_SOURCE_DIR;
  KeyDir keys;
  // The timing watchdogs widened (robot_file.hpp says why), and the 25 ms motor watchdog too:
  // a stall longer than that would latch the motors, which is not what this test is about.
  const std::string robot = testing::robot_file_with_wide_timing(
      root, keys.dir / "rig", {{"motor_timeout_ms: 25", "motor_timeout_ms: 100"}});
  ASSERT_FALSE(robot.empty()) << "dhand_sawyer.yaml's watchdogs changed: update this test";
  const robot::Description d = robot::load_description(robot);
  ASSERT_EQ(d.watchdogs.reply_missing_cycles, 200);
  const std::string key_file = keys.write("auth.key", 0600);
  const msg::AuthKey key = msg::AuthKey::load(key_file);
  Host host(d);
  ASSERT_TRUE(host.good());

  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene",
                        root + "/models/scenes/valve.xml", "--lcm-url", kUrl},
                       log_path("bad_input_sim"));
  ASSERT_TRUE(sim.started());
  std::this_thread::sleep_for(500ms);  // the sim's buses and motors up before the controller
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--auth-key",
                         key_file, "--lcm-url", kUrl},
                        log_path("bad_input_ctrl"));
  ASSERT_TRUE(ctrl.started());
  // The host stands for a learning machine of its own; on this shared 2-core VM a normal-priority
  // test process is preempted for hundreds of ms at times, the controller (rightly) HOLDs, and
  // the bad traffic would then meet a holding robot. SCHED_FIFO 10, below the sim (70) and the
  // controller's RT thread (80), after spawning them so they do not inherit it.
  sched_param host_priority{};
  host_priority.sched_priority = 10;
  if (sched_setscheduler(0, SCHED_FIFO, &host_priority) != 0)
    std::printf("[ bad input] host SCHED_FIFO refused: %s\n", std::strerror(errno));
  ASSERT_TRUE(
      host.spin_until([&] { return host.status && host.status->mode == C::MODE_IDLE; }, 30s))
      << (host.status ? "mode " + std::to_string(host.status->mode) + ", fault bits " +
                            std::to_string(host.status->fault_bits) + "\n"
                      : std::string("no status\n"))
      << ctrl.log() << sim.log();
  EXPECT_EQ(host.status->auth_enabled, 1) << "the status says authentication is on";
  EXPECT_NE(ctrl.log().find("authentication is ON"), std::string::npos) << ctrl.log();

  BadTraffic traffic(d, key);
  int64_t sent_action[5] = {}, sent_command[5] = {};
  int64_t n_sent = 0;
  // Waits for the status that counts everything sent so far.
  auto counted = [&](const char* what) {
    const bool ok = host.spin_until(
        [&] {
          return host.status->rejected_action == total(sent_action) &&
                 host.status->rejected_command == total(sent_command);
        },
        3s);
    EXPECT_TRUE(ok) << what << ": status counts " << host.status->rejected_action << " actions, "
                    << host.status->rejected_command << " commands; sent " << total(sent_action)
                    << ", " << total(sent_command)
                    << "; last reason: " << host.status->last_reject_reason;
    return ok;
  };

  // 1. IDLE: actions before any session.
  for (int i = 0; i < kNoSessionActions; ++i) {
    host.send(msg::kChannelAction, encode(traffic.moving_action(kSession, i)));
    ++sent_action[C::REJECT_NO_SESSION];
    ++n_sent;
    ASSERT_TRUE(counted("no-session actions"));
  }

  // 2. Start the session (command seq 10), wait for RUNNING, hold with valid enable_mask-0
  // actions, and note where every joint is.
  const Bytes start =
      encode(traffic.signed_command(command_t::VERB_START_SESSION, kSession, /*seq=*/10));
  host.send(msg::kChannelCommand, start);
  ASSERT_TRUE(host.spin_until([&] { return host.status->mode == C::MODE_RUNNING; }, 5s))
      << ctrl.log();
  int64_t valid_seq = 100;
  Bytes valid;
  // UDP may lose a datagram: a keep-alive not seen within 60 ms is sent again (a real host sends
  // one every policy step anyway); the re-sends are counted and reported.
  int keep_alive_resends = 0;
  auto keep_alive = [&] {
    for (int attempt = 0; attempt < 40; ++attempt) {
      if (attempt > 0) ++keep_alive_resends;
      action_t a = traffic.moving_action(kSession, ++valid_seq);
      a.enable_mask = 0;  // every group holds its target: a valid action that moves nothing
      msg::sign(a, key);
      valid = encode(a);
      host.send(msg::kChannelAction, valid);
      const int64_t before = host.statuses;
      if (host.spin_until(
              [&] { return host.statuses > before + 1 && host.status->action_age_us < 50'000; },
              60ms))
        return true;
    }
    return false;
  };
  ASSERT_TRUE(keep_alive());
  for (int k = 0; k < 5; ++k) {  // settle after homing, still RUNNING
    host.spin_until([] { return false; }, 50ms);
    ASSERT_TRUE(keep_alive());
  }
  ASSERT_EQ(host.status->mode, C::MODE_RUNNING);
  ASSERT_EQ(host.q.size(), d.joints.size());
  host.held = host.q;
  host.reset_watch();
  host.watching = true;
  const int64_t cycles_before = host.status->cycles, overruns_before = host.status->overruns;

  // 3. The bad traffic, one action and kCommandsPerRound commands per round.
  const auto t0 = Clock::now();
  auto last_keep_alive = Clock::now();
  double slowest_round_ms = 0;
  int64_t command_seq = 10;  // newest accepted command seq of the session (start_session's)
  int resumes = 0;
  auto keep_alive_missed = [&](int round) {
    std::ostringstream why;
    why << "keep-alive action not seen: mode " << int{host.status->mode} << ", fault bits "
        << host.status->fault_bits << ", events " << testing::join_events(host.events)
        << ", action age " << host.status->action_age_us << " us, rejected "
        << host.status->rejected_action << " (sent " << total(sent_action) << "), "
        << host.status->last_reject_reason << ", round " << round;
    return why.str();
  };
  for (int round = 0; round < kBadActions; ++round) {
    const auto round_start = Clock::now();
    if (Clock::now() - last_keep_alive > 60ms) {
      ASSERT_TRUE(keep_alive()) << keep_alive_missed(round);
      last_keep_alive = Clock::now();
    }
    if (host.status->mode == C::MODE_HOLD) {  // the host stalled > 200 ms: resume, count it
      ++resumes;
      host.send(msg::kChannelCommand,
                encode(traffic.signed_command(command_t::VERB_RESUME, kSession, ++command_seq)));
      ASSERT_TRUE(host.spin_until([&] { return host.status->mode == C::MODE_RUNNING; }, 3s));
      ASSERT_TRUE(keep_alive());
      last_keep_alive = Clock::now();
    }
    const Bad a = traffic.bad_action(kSession, valid_seq, valid);
    host.send(msg::kChannelAction, a.bytes);
    ++sent_action[a.reason];
    ++n_sent;
    ASSERT_TRUE(counted(a.kind)) << "round " << round;
    if (Clock::now() - last_keep_alive > 60ms) {  // the bad action is consumed: the slot is free
      ASSERT_TRUE(keep_alive()) << keep_alive_missed(round);
      last_keep_alive = Clock::now();
    }
    for (int k = 0; k < kCommandsPerRound; ++k) {
      const Bad c = traffic.bad_command(kSession, command_seq, start);
      host.send(msg::kChannelCommand, c.bytes);
      ++sent_command[c.reason];
    }
    n_sent += kCommandsPerRound;
    ASSERT_TRUE(counted("commands")) << "round " << round;
    slowest_round_ms =
        std::max(slowest_round_ms,
                 std::chrono::duration<double, std::milli>(Clock::now() - round_start).count());
    ASSERT_TRUE(host.status->mode == C::MODE_RUNNING || host.status->mode == C::MODE_HOLD)
        << "round " << round << " after a " << a.kind << ": " << host.status->last_reject_reason
        << "; mode " << int{host.status->mode} << ", fault bits " << host.status->fault_bits
        << ", last event: " << (host.events.empty() ? "none" : host.events.back())
        << "; action age " << host.status->action_age_us << " us; slowest round "
        << slowest_round_ms << " ms";
  }
  ASSERT_TRUE(keep_alive());
  host.spin_until([] { return false; }, 100ms);
  host.watching = false;
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const int64_t cycles = host.status->cycles - cycles_before;
  const int64_t overruns = host.status->overruns - overruns_before;

  std::printf(
      "[ bad input] %lld datagrams in %.1f s (slowest round %.0f ms); actions: %s; "
      "commands: %s\n",
      static_cast<long long>(n_sent), seconds, slowest_round_ms, counts(sent_action).c_str(),
      counts(sent_command).c_str());
  std::printf(
      "[ bad input] max excursion %.2e rad (joint %d); %lld cycles, %lld overruns; max "
      "period %.0f us, wake-up latency %.0f us, compute %.0f us\n",
      host.worst_excursion_rad, host.worst_joint, static_cast<long long>(cycles),
      static_cast<long long>(overruns), host.max_period_us, host.max_latency_us,
      host.max_compute_us);
  EXPECT_EQ(n_sent, 5000);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(host.status->rejected_action_by_reason[k], sent_action[k]) << "reason " << k;
    EXPECT_EQ(host.status->rejected_command_by_reason[k], sent_command[k]) << "reason " << k;
  }
  EXPECT_EQ(host.status->rejected_mocap, 0);
  EXPECT_LT(host.worst_excursion_rad, kNoMotionRad)
      << "joint "
      << (host.worst_joint >= 0 ? d.joints[static_cast<std::size_t>(host.worst_joint)].name : "");
  // HOLD only when the host itself stalled (action_timeout), never FAULT or SAFE_IDLE.
  std::printf("[ bad input] host stalls resumed from HOLD: %d; keep-alives re-sent: %d\n", resumes,
              keep_alive_resends);
  EXPECT_TRUE(host.worst_mode_change == -1 || host.worst_mode_change == C::MODE_HOLD)
      << "mode " << host.worst_mode_change;
  // Measured 0 to 8 stalls per run on this VM at load 5-18; more means the host, not the
  // controller, is broken.
  EXPECT_LE(resumes, 20) << "the host kept the session RUNNING nearly all the time";
  const int64_t timeout_bit = int64_t{1} << safety_event_t::CODE_ACTION_TIMEOUT;
  EXPECT_EQ(host.fault_bits_seen & ~timeout_bit, 0) << "faults seen: " << host.fault_bits_seen;
  EXPECT_GT(cycles, static_cast<int64_t>(seconds * 900)) << "1 kHz kept";
  // Overruns are this VM's wake-up stalls (robot_file_with_wide_timing), not the traffic: the
  // gate runs in the comms thread, below the RT thread's priority. Measured 5-11 in ~31k cycles
  // on a quiet VM (a stall costs one overrun: the deadlines it passed are dropped): at most 2 %.
  EXPECT_LE(overruns, cycles / 50 + 1);

  // 4. A well-formed target beyond the range is accepted and clamped to the soft range.
  const std::vector<int> hand = d.hand_joints();
  const auto j = static_cast<std::size_t>(hand[1]);
  const robot::Limits& l = d.joints[j].limits;
  const double soft_max = l.position_max_rad - l.soft_margin_rad;
  const int64_t rejected_before = host.status->rejected_action;
  double worst_over = -HUGE_VAL;
  const double home = d.joints[j].home_rad;
  const auto until = Clock::now() + 4s;
  while (Clock::now() < until) {
    action_t a = traffic.moving_action(kSession, ++valid_seq);
    for (std::size_t h = 0; h < hand.size(); ++h)
      a.hand_q_target[h] = d.joints[static_cast<std::size_t>(hand[h])].home_rad;
    a.hand_q_target[1] = l.position_max_rad + 1.0;  // 1 rad beyond the hard range
    a.enable_mask = 1 << d.joints[j].action_group_index;
    msg::sign(a, key);
    host.send(msg::kChannelAction, encode(a));
    host.spin_until([] { return false; }, 50ms);
    worst_over = std::max(worst_over, host.q[j] - soft_max);
  }
  std::printf("[ bad input] out-of-range target: %s at %.4f rad, soft max %.4f, hard max %.4f\n",
              d.joints[j].name.c_str(), host.q[j], soft_max, l.position_max_rad);
  EXPECT_EQ(host.status->rejected_action, rejected_before) << "out of range is not malformed";
  // The setpoint is clamped to the soft limit; the finger goes toward it at the limiter's pace
  // (in the valve scene it may meet the valve before), and never past it (0.02 rad: PD error).
  EXPECT_GT(host.q[j], home + 0.3) << "the joint followed the clamped target";
  EXPECT_LT(worst_over, 0.02) << "and never went past the soft limit";
  EXPECT_NE(std::find_if(host.events.begin(), host.events.end(),
                         [](const std::string& e) {
                           return e.find("position_soft_limit") != std::string::npos;
                         }),
            host.events.end())
      << "a soft-limit CLAMP event was published";

  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
  sim.signal(SIGTERM);
  sim.wait_exit(10s);
}

// Authentication switched off is said at start and in every status; a key file that group or
// others can read refuses the start before any bus is opened.
TEST(BadInput, AuthenticationOffIsAnnouncedAndAnUnsafeKeyRefusesTheStart) {
  if (!in_netns()) GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  const std::string root = MTRF_SOURCE_DIR;
  const std::string robot = root + "/config/robots/dhand_sawyer.yaml";
  const robot::Description d = robot::load_description(robot);
  KeyDir keys;
  for (mode_t mode : {mode_t{0644}, mode_t{0640}, mode_t{0604}, mode_t{0660}}) {
    char name[16];
    std::snprintf(name, sizeof name, "key%04o", static_cast<unsigned>(mode));
    const std::string key_file = keys.write(name, mode);
    testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--auth-key",
                           key_file, "--lcm-url", kUrl},
                          log_path("bad_key_ctrl"));
    EXPECT_EQ(ctrl.wait_exit(20s), 1) << ctrl.log();
    char expected[64];
    std::snprintf(expected, sizeof expected, "has mode %04o: must be 0600",
                  static_cast<unsigned>(mode));
    EXPECT_NE(ctrl.log().find(expected), std::string::npos) << ctrl.log();
    EXPECT_EQ(ctrl.log().find("shm bus"), std::string::npos) << "no bus was opened: " << ctrl.log();
  }
  {  // neither switch: refused too (authentication is never off by default)
    testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lcm-url", kUrl},
                          log_path("no_switch_ctrl"));
    EXPECT_EQ(ctrl.wait_exit(20s), 2) << ctrl.log();
    EXPECT_NE(ctrl.log().find("choose --auth-key FILE"), std::string::npos) << ctrl.log();
  }
  Host host(d);
  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene",
                        root + "/models/scenes/valve.xml", "--lockstep", "--lcm-url", kUrl},
                       log_path("no_auth_sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lockstep",
                         "--no-auth", "--lcm-url", kUrl},
                        log_path("no_auth_ctrl"));
  ASSERT_TRUE(host.spin_until([&] { return host.status.has_value(); }, 30s)) << ctrl.log();
  EXPECT_EQ(host.status->auth_enabled, 0) << "the status says authentication is off";
  EXPECT_NE(ctrl.log().find("authentication is OFF (--no-auth)"), std::string::npos) << ctrl.log();
  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
}

}  // namespace
}  // namespace mtrf
