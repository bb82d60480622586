// LCM action-to-torque latency in realtime mode: from the moment a host publishes an ACTION to
// the end of the control cycle that computed torques from it and wrote them to the bus.
//
// In one process, over real UDP multicast (run it inside scripts/netns-run): the real Comms
// (decode, validation, HMAC-SHA256 check, session and seq gates, the mailbox to the RT thread)
// and the real Controller stepped at 1 kHz by DeadlineClock on an RT thread (SCHED_FIFO when
// permitted), against the loopback bus with the virtual motor firmware and a simple plant
// answering from a third thread (tests/rt_controller/loopback_rig.hpp). A host thread opens a
// session and publishes signed actions at 50 Hz, each moving the fingers by a few mrad, noting
// CLOCK_MONOTONIC just before lcm.publish(); the RT thread notes CLOCK_MONOTONIC after the
// step_rt() whose state first shows that action's seq as applied. Same clock, same process: the
// difference is the latency (it includes the wait for the next 1 ms cycle).
//
// Prints one JSON line: {"bench": "action_to_torque", "actions": N, "p50_us", "p99_us", "max_us",
// "lost": actions never applied, "bus_load_median": {bus: fraction of capacity, the median of
// CTRL_STATUS's measured load while the actions ran}, "rt_setup": "..."}.
// Usage: mtrf_bench_action_latency [--actions N] [--lcm-url URL]

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "loopback_rig.hpp"
#include "mtrf/msg/action.hpp"
#include "mtrf/msg/auth.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/command.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/rt_controller/comms.hpp"
#include "mtrf/rt_controller/deadline_clock.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"
#include "mtrf/rt_controller/rt_setup.hpp"

#include "../common/percentile.hpp"

namespace {

using namespace mtrf;

using mtrf::bench::percentile;

template <class Msg>
void publish(lcm::LCM& lcm, const std::string& channel, const Msg& m) {
  std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  lcm.publish(channel, b.data(), static_cast<unsigned>(b.size()));
}

// CTRL_STATUS's measured load of each bus (frames on the wire per status interval), while on.
struct LoadRecorder {
  std::vector<std::vector<double>>* load;
  bool on = false;
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    controller_status_t s;
    if (!on || s.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
    for (std::size_t b = 0; b < load->size() && b < s.bus_load.size(); ++b)
      (*load)[b].push_back(s.bus_load[b]);
  }
};

// Handles LCM traffic for `ms` milliseconds.
void spin_for(lcm::LCM& lcm, int ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < until) lcm.handleTimeout(2);
}

}  // namespace

int main(int argc, char** argv) {
  int n_actions = 500;
  std::string url;  // "": LCM_DEFAULT_URL (ttl 0 inside scripts/netns-run)
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--actions") == 0) n_actions = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--lcm-url") == 0) url = argv[i + 1];
  }
  constexpr int64_t kSession = 1;
  const auto n = static_cast<std::size_t>(n_actions);

  rt::testing::LoopbackRig rig;
  // The bench measures latency, not this VM's stalls: a plant thread descheduled for 5 ms would
  // fault the controller on missing replies (reply_timeout) and end the bench; the realtime
  // process tests widen the same watchdog (tests/integration/robot_file.hpp).
  rig.config.reply_missing_cycles = 100;
  rig.controller =
      std::make_unique<rt::Controller>(rig.config, *rig.joint_bus, rig.gravity, rig.channels);
  rig.q = rig.home();
  if (!rig.bring_up()) {
    std::fprintf(stderr, "controller did not home\n");
    return 1;
  }
  const robot::Description& d = rig.description;
  rt::MjcfModel model(d.resolve_path(d.models.kinematics_mjcf), d);
  rt::Kinematics kinematics(model, d);
  std::string secret(32, '\0');
  for (std::size_t i = 0; i < secret.size(); ++i) secret[i] = static_cast<char>(i * 37 + 11);
  const msg::AuthKey key = msg::AuthKey::from_bytes(secret);
  rt::CommsConfig config;
  config.lcm_url = url;
  config.key = key;
  rt::Comms comms(d, rig.channels, kinematics, config);

  std::atomic<bool> stop{false};
  std::thread plant([&] {
    rt::RtSetup sim_rt;  // as sim_bridge's physics thread: SCHED_FIFO below the controller
    sim_rt.priority = 70;
    rt::apply_rt_setup(sim_rt);
    std::vector<hw::Bus*> sim_ends;
    for (std::size_t b = 1; b < rig.owned.size(); b += 2) sim_ends.push_back(rig.owned[b].get());
    double t = 0;
    while (!stop.load()) {
      bool got = false;
      for (hw::Bus* b : sim_ends)
        got = b->wait_rt(std::chrono::milliseconds(5)) == hw::WaitResult::kReady || got;
      if (!got) continue;
      rig.plant_period(t);
      t += rig.config.period_s;
    }
  });

  // seq k (1..n) published at published_ns[k - 1], first applied at applied_ns[k - 1].
  std::vector<std::atomic<int64_t>> published_ns(n), applied_ns(n);
  for (std::size_t i = 0; i < n; ++i) published_ns[i] = applied_ns[i] = 0;
  std::string rt_report;
  std::atomic<bool> rt_ready{false};
  std::atomic<bool> running{false};  // the controller is RUNNING the session (written by RT)
  std::thread rt_thread([&] {
    rt_report = rt::apply_rt_setup(rt::RtSetup{}).summary();
    rt_ready = true;
    rt::DeadlineClock clock(1'000'000'000LL / d.rates.control_hz);
    int64_t last_seq = -1;
    while (!stop.load(std::memory_order_relaxed)) {
      const rt::DeadlineClock::Tick tick = clock.wait_rt();
      rig.controller->step_rt(tick.wake_ns, 0);
      const int64_t seq = rig.controller->last_state().action_seq_applied;
      if (seq != last_seq && seq >= 1 && seq <= n_actions)
        applied_ns[static_cast<std::size_t>(seq - 1)] = rt::monotonic_now_ns();
      last_seq = seq;
      running.store(rig.controller->last_state().mode == safety::Mode::Running,
                    std::memory_order_relaxed);
    }
  });
  while (!rt_ready.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  // The host: a session, then signed actions at 50 Hz.
  std::atomic<bool> host_done{false};
  std::vector<std::vector<double>> bus_load(static_cast<std::size_t>(d.buses.size()));
  std::thread host([&] {
    lcm::LCM lcm(url);
    const msg::Layout layout = robot::to_message_layout(d);
    LoadRecorder recorder{&bus_load};
    lcm.subscribe(msg::channel(d.id, msg::kChannelControllerStatus), &LoadRecorder::on_status,
                  &recorder);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    command_t start = msg::make_command(command_t::VERB_START_SESSION, kSession);
    start.utime = msg::utime_now();
    start.seq = 1;
    msg::sign(start, key);
    publish(lcm, msg::channel(d.id, msg::kChannelCommand), start);
    // Homing to the session start and RUNNING: the controller's own time, about 1-3 s.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!running.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::vector<int> hand = d.hand_joints();
    for (int k = 1; k <= n_actions; ++k) {
      action_t a = msg::make_action(layout);
      a.utime = msg::utime_now();
      a.seq = k;
      a.session_id = kSession;
      for (std::size_t h = 0; h < hand.size(); ++h)
        a.hand_q_target[h] =
            d.joints[static_cast<std::size_t>(hand[h])].home_rad + (k % 2 == 0 ? 0.005 : -0.005);
      a.ee_pos_target[0] = 0.6;
      a.ee_pos_target[2] = 0.3;
      a.ee_quat_target[0] = 1.0;
      a.enable_mask = ((1 << d.action_groups.size()) - 1) & ~1;  // the fingers; the arm holds
      msg::sign(a, key);
      published_ns[static_cast<std::size_t>(k - 1)] = rt::monotonic_now_ns();
      publish(lcm, msg::channel(d.id, msg::kChannelAction), a);
      recorder.on = true;
      spin_for(lcm, 20);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    host_done = true;
  });

  // The comms side, as rt_controller's realtime loop runs it (wall clock, 1 ms waits).
  const int64_t status_ns = 1'000'000'000LL / d.rates.status_hz;
  int64_t next_status = rt::monotonic_now_ns() + status_ns;
  while (!host_done.load()) {
    comms.wait_inbound(1, rt::monotonic_now_ns());
    comms.collect();
    const int64_t now = rt::monotonic_now_ns();
    if (now >= next_status) {
      comms.publish_status(now);
      next_status += status_ns;
    }
  }
  host.join();
  stop = true;
  rt_thread.join();
  plant.join();

  std::string loads;
  for (std::size_t b = 0; b < bus_load.size(); ++b) {
    char item[96];
    std::snprintf(item, sizeof item, "%s\"%s\": %.3f", b ? ", " : "", d.buses[b].name.c_str(),
                  bus_load[b].empty() ? -1.0 : percentile(bus_load[b], 0.5));
    loads += item;
  }
  std::vector<double> latency_us;
  int lost = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (applied_ns[i] == 0 || published_ns[i] == 0) {
      ++lost;
      continue;
    }
    latency_us.push_back(static_cast<double>(applied_ns[i] - published_ns[i]) / 1000.0);
  }
  if (latency_us.empty()) {
    std::fprintf(stderr, "no action was applied (mode %s, actions accepted %lld)\n",
                 safety::to_string(rig.mode()), static_cast<long long>(comms.actions_accepted()));
    return 1;
  }
  std::printf(
      "{\"bench\": \"action_to_torque\", \"actions\": %zu, \"p50_us\": %.1f, \"p99_us\": %.1f, "
      "\"max_us\": %.1f, \"lost\": %d, \"mode\": \"%s\", \"fault_bits\": %llu, \"auth\": true, "
      "\"bus_load_median\": {%s}, \"rt_setup\": \"%s\"}\n",
      latency_us.size(), percentile(latency_us, 0.5), percentile(latency_us, 0.99),
      *std::max_element(latency_us.begin(), latency_us.end()), lost, safety::to_string(rig.mode()),
      static_cast<unsigned long long>(rig.controller->last_state().fault_bits), loads.c_str(),
      rt_report.c_str());
  return 0;
}
