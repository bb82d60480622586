#include "mtrf/rt_controller/run_loop.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

#include "mtrf/rt_controller/deadline_clock.hpp"
#include "mtrf/rt_controller/service_notify.hpp"

namespace mtrf::rt {
namespace {

float us(int64_t ns) {
  return static_cast<float>(static_cast<double>(ns) / 1000.0);
}

// The end of a loop (SIGTERM, or a shutdown the controller accepted): a controlled stop first,
// then the loop ends and the caller disables the motors. Done once the robot is at rest, or
// after kMaxStop_s of braking (control time, and wall time: a lockstep sim may have gone)
// whatever it does. One clock read per cycle once stopping, none before.
class ControlledStop {
 public:
  explicit ControlledStop(int control_hz)
      : max_cycles_(static_cast<int64_t>(kMaxStop_s * control_hz)) {}
  bool done_rt(Controller& controller, bool stop_requested) {
    if (!stopping_ && (stop_requested || controller.last_state().shutdown_requested)) {
      stopping_ = true;
      started_ = std::chrono::steady_clock::now();
      controller.begin_stop_rt();
      return false;  // at least one cycle of braking
    }
    if (!stopping_) return false;
    const bool late =
        std::chrono::steady_clock::now() - started_ > std::chrono::duration<double>(kMaxStop_s);
    return controller.stopped_rt() || ++cycles_ > max_cycles_ || late;
  }

 private:
  static constexpr double kMaxStop_s = 2.0;
  int64_t max_cycles_;
  int64_t cycles_ = 0;
  bool stopping_ = false;
  std::chrono::steady_clock::time_point started_{};
};

}  // namespace

LoopResult run_realtime(const robot::Description& d, Controller& controller, Comms& comms,
                        ControllerChannels& channels, const LoopOptions& options,
                        const std::atomic<bool>& stop) {
  LoopResult result;
  const int64_t period_ns = 1'000'000'000LL / d.rates.control_hz;
  std::atomic<bool> rt_done{false};
  std::atomic<int64_t> cycles{0};
  std::atomic<int> rt_status{0};  // 0 starting, 1 running, -1 refused
  std::string rt_message;

  std::thread rt([&] {
    const RtReport report = apply_rt_setup(options.rt);
    rt_message = report.summary();
    if (!report.all_ok() && options.require_rt) {
      rt_status = -1;
      rt_done = true;
      return;
    }
    rt_status = 1;
    DeadlineClock clock(period_ns);
    int64_t previous_wake = clock.next_deadline_ns() - period_ns;
    int64_t lateness = 0;
    ControlledStop ending(d.rates.control_hz);
    while (options.max_cycles < 0 || cycles.load(std::memory_order_relaxed) < options.max_cycles) {
      if (ending.done_rt(controller, stop.load(std::memory_order_relaxed))) break;
      const DeadlineClock::Tick tick = clock.wait_rt();
      controller.step_rt(tick.wake_ns, lateness);
      const int64_t end = monotonic_now_ns();
      CycleSample s;
      s.cycle = cycles.fetch_add(1, std::memory_order_relaxed) + 1;
      s.period_us = us(tick.wake_ns - previous_wake);
      s.wakeup_latency_us = us(tick.latency_ns());
      s.compute_us = us(end - tick.wake_ns);
      lateness = clock.overrun_ns(tick, end);
      s.overrun = lateness > 0;
      s.skipped_periods = tick.skipped_periods;
      channels.samples.push(s);
      previous_wake = tick.wake_ns;
    }
    rt_done = true;
  });

  // Say once, at start, how the RT set-up went (the RT thread itself never logs).
  while (rt_status.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::fprintf(stderr, "rt_controller: %s%s\n", rt_message.c_str(),
               rt_status.load() == 1 && rt_message.find("complete") == std::string::npos
                   ? " (running anyway; --require-rt refuses)"
                   : "");

  // Comms side on this thread, paced by the wall clock; systemd hears that the loop runs, and
  // its watchdog is pinged only while the RT loop's cycles advance.
  ServiceNotifier service;
  if (rt_status.load() == 1) service.ready();
  bool said_stopping = false;
  const int64_t status_ns = 1'000'000'000LL / d.rates.status_hz;
  const int64_t policy_ns = 1'000'000'000LL / d.rates.policy_hz;
  int64_t next_status = monotonic_now_ns() + status_ns;
  int64_t next_policy = monotonic_now_ns() + policy_ns;
  while (!rt_done.load()) {
    comms.wait_inbound(1, monotonic_now_ns());
    comms.collect();
    const int64_t now = monotonic_now_ns();
    if (now >= next_status) {
      comms.publish_status(now);
      next_status += status_ns;
    }
    if (now >= next_policy) {
      comms.publish_observation(now);
      next_policy += policy_ns;
    }
    service.alive(cycles.load(std::memory_order_relaxed), std::chrono::steady_clock::now());
    if (!said_stopping && stop.load(std::memory_order_relaxed)) {
      service.stopping();
      said_stopping = true;
    }
  }
  rt.join();
  comms.collect();
  comms.publish_status(monotonic_now_ns());
  result.cycles = cycles.load();
  result.message = rt_message;
  if (rt_status.load() == -1) {
    result.exit_code = 3;
    result.message = "real-time set-up refused (--require-rt): " + rt_message;
  }
  return result;
}

LoopResult run_lockstep(const robot::Description& d, Controller& controller, Comms& comms,
                        ControllerChannels& channels, JointBus& bus, const LoopOptions& options,
                        const std::atomic<bool>& stop) {
  LoopResult result;
  const int64_t period_ns = 1'000'000'000LL / d.rates.control_hz;
  const int status_every = d.rates.control_hz / d.rates.status_hz;
  const int policy_every = d.rates.control_hz / d.rates.policy_hz;
  int64_t now = 0;  // virtual time
  int64_t lost_peer_waits = 0;
  bool idle_waited = false;  // the current IDLE period's first policy step has waited
  ControlledStop ending(d.rates.control_hz);
  while (options.max_cycles < 0 || result.cycles < options.max_cycles) {
    if (ending.done_rt(controller, stop.load(std::memory_order_relaxed))) break;
    const auto t0 = std::chrono::steady_clock::now();
    controller.step_rt(now, 0);
    ++result.cycles;
    if (options.step_plant) options.step_plant();
    // The sim answers this cycle's commands; its replies are the next cycle's input. It flushes
    // its buses in order: waiting on the last one first, the others are ready when it is, so a
    // cycle costs one wake-up, not one per bus. The sim is the clock: a sim that is late (a
    // loaded machine descheduling it) is waited for, up to reply_timeout_ms for all buses
    // together, so load slows a lockstep run down without changing it.
    const auto replies_due =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(options.reply_timeout_ms);
    for (std::size_t b = bus.bus_count(); b-- > 0;) {
      const auto left = std::max(replies_due - std::chrono::steady_clock::now(),
                                 std::chrono::steady_clock::duration::zero());
      const hw::WaitResult w = bus.bus(b).wait_rt(left);
      if (w == hw::WaitResult::kPeerLost) ++lost_peer_waits;
    }
    const auto t1 = std::chrono::steady_clock::now();
    CycleSample s;
    s.cycle = result.cycles;
    s.period_us = us(period_ns);
    s.compute_us = us(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    channels.samples.push(s);

    // IDLE takes host input at policy steps only (below), so a command lands on a policy step
    // whenever it was sent; every other mode reads it every cycle.
    const bool policy_step = result.cycles % policy_every == 0;
    if (controller.mode() != safety::Mode::Idle || policy_step) comms.drain_inbound(now);
    comms.collect();
    if (result.cycles % status_every == 0) comms.publish_status(now);
    if (controller.mode() != safety::Mode::Idle) idle_waited = false;
    if (policy_step) {
      // RUNNING waits up to action_timeout_ms for the host's answer. HOLD (the host is already
      // late) waits at most one policy period of wall time per step: virtual time then runs no
      // faster than on the robot, so a late host has the same 1.8 s to resume as there, and a
      // host that is gone for good ends in SAFE_IDLE as soon as on the robot, ready for the
      // next session (a restarted host).
      const safety::Mode mode = controller.mode();
      if (mode == safety::Mode::Running || mode == safety::Mode::Hold) {
        comms.exchange_observation(now, mode == safety::Mode::Running ? options.action_timeout_ms
                                                                      : 1000 / d.rates.policy_hz);
      } else if (mode == safety::Mode::Fault) {
        // FAULT waits like HOLD: the host's fault policy paces its resets on the wall clock, so
        // virtual time running free would stretch every reset (and a soak's recovery deadline)
        // by the machine's speed-up. A command ends the wait at once.
        comms.wait_for_command(now, 1000 / d.rates.policy_hz);
      } else if (mode == safety::Mode::Idle && !idle_waited) {
        // The first policy step of IDLE (after homing or a reset) waits the same for a command:
        // a host that waits for IDLE to start its session then always starts it on that step,
        // whatever the machine's load, and lockstep runs stay bit-identical. Later IDLE steps
        // run free (a controller nobody serves, as in the fault tests, does not crawl).
        comms.wait_for_command(now, options.action_timeout_ms);
        idle_waited = true;
      } else {
        comms.publish_observation(now);
      }
      comms.drain_inbound(now);
    }
    now += period_ns;
  }
  result.message = "lockstep: " + std::to_string(result.cycles) + " cycles, " +
                   std::to_string(lost_peer_waits) + " waits with the sim gone";
  return result;
}

}  // namespace mtrf::rt
