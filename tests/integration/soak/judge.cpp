#include "judge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include <mtrf/controller_status_t.hpp>

#include "mtrf/hw/protocol.hpp"
#include "mtrf/msg/controller_status.hpp"
#include "mtrf/safety/types.hpp"

namespace mtrf::soak {
namespace {

using C = controller_status_t;

// A stretch of consecutive statuses in FAULT: [first, last].
struct Episode {
  std::size_t first = 0, last = 0;
  int64_t latched = 0;
  bool attributed = false;
};

std::vector<Episode> fault_episodes(const std::vector<StatusSample>& s) {
  std::vector<Episode> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].mode != C::MODE_FAULT) continue;
    if (out.empty() || out.back().last + 1 != i || s[out.back().last].mode != C::MODE_FAULT) {
      out.push_back({i, i, 0, false});
    }
    out.back().last = i;
    out.back().latched |= s[i].fault_bits;
  }
  return out;
}

Episode* episode_of(std::vector<Episode>& episodes, std::size_t index) {
  for (Episode& e : episodes)
    if (index >= e.first && index <= e.last) return &e;
  return nullptr;
}

// Index of the first status at or after utime (s.size() if none).
std::size_t first_at_or_after(const std::vector<StatusSample>& s, int64_t utime) {
  return static_cast<std::size_t>(
      std::lower_bound(s.begin(), s.end(), utime,
                       [](const StatusSample& a, int64_t t) { return a.utime < t; }) -
      s.begin());
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// From status index `from` (in FAULT): reset accepted (IDLE) and then RUNNING in a session newer
// than `old_session`. Returns the index of that RUNNING status, or s.size().
std::size_t recovery_index(const std::vector<StatusSample>& s, std::size_t from,
                           int64_t old_session) {
  std::size_t i = from;
  while (i < s.size() && s[i].mode != C::MODE_IDLE) ++i;
  while (i < s.size() && !(s[i].mode == C::MODE_RUNNING && s[i].session_id > old_session)) ++i;
  return i;
}

}  // namespace

std::string code_names(int64_t bits) {
  std::string out;
  for (int code = 1; code < 64; ++code) {
    if (((bits >> code) & 1) == 0) continue;
    if (!out.empty()) out += ", ";
    out += safety::to_string(static_cast<safety::FaultCode>(code));
  }
  return out.empty() ? "none" : out;
}

void check_limits(const joint_state_t& s, const robot::Description& robot,
                  std::vector<LimitExcess>& out) {
  const std::size_t n =
      std::min<std::size_t>(robot.joints.size(), static_cast<std::size_t>(std::max(0, s.n_joints)));
  for (std::size_t j = 0; j < n; ++j) {
    const robot::Limits& l = robot.joints[j].limits;
    const double q = s.q[j], tau = s.tau[j];
    if (!(q >= l.position_min_rad && q <= l.position_max_rad)) {
      out.push_back({s.utime, static_cast<int>(j), "position", q,
                     q < l.position_min_rad ? l.position_min_rad : l.position_max_rad});
    }
    // A torque clamped at its limit reads up to half the reply's wire step above it.
    namespace p = hw::protocol;
    const double rounding_Nm =
        p::reply_torque_half_step_Nm(p::scale_class_for(l.torque_Nm, l.velocity_rad_s)) + 1e-9;
    if (!(std::abs(tau) <= l.torque_Nm + rounding_Nm))
      out.push_back({s.utime, static_cast<int>(j), "torque", tau, l.torque_Nm});
  }
}

std::optional<int64_t> wall_time_of(const std::vector<SimClockSample>& clock, double sim_s) {
  // Per sim run (sim time restarts when sim_bridge does): the earliest publication relative to
  // its sim time is the least delayed one, so start = min(utime - sim_s).
  std::size_t i = 0;
  while (i < clock.size()) {
    std::size_t end = i + 1;
    while (end < clock.size() && clock[end].sim_s >= clock[end - 1].sim_s) ++end;
    if (clock[end - 1].sim_s >= sim_s) {
      // Locally (records within 5 s of sim time): robust to a drifting sim clock.
      int64_t start = INT64_MAX;
      for (int pass = 0; pass < 2 && start == INT64_MAX; ++pass) {
        for (std::size_t k = i; k < end; ++k) {
          if (pass == 0 && std::abs(clock[k].sim_s - sim_s) > 5.0) continue;
          start = std::min(
              start, clock[k].utime - static_cast<int64_t>(std::llround(clock[k].sim_s * 1e6)));
        }
      }
      return start + static_cast<int64_t>(std::llround(sim_s * 1e6));
    }
    i = end;
  }
  return std::nullopt;
}

double sim_late_ms_near(const std::vector<SimClockSample>& clock, int64_t utime, double window_ms) {
  double worst_s = 0;
  for (const SimClockSample& c : clock) {
    if (std::abs(static_cast<double>(c.utime - utime)) <= window_ms * 1e3)
      worst_s = std::max(worst_s, c.late_s);
  }
  return worst_s * 1e3;
}

bool stall_explains(int64_t fault_bits, double sim_late_ms, const robot::Description& robot) {
  if ((fault_bits & (int64_t{1} << static_cast<int>(safety::FaultCode::DeadlineMiss))) != 0)
    return true;
  const double cycle_ms = 1000.0 / robot.rates.control_hz;
  return sim_late_ms >= (robot.watchdogs.reply_missing_cycles - 2) * cycle_ms;
}

Judgement judge(const std::vector<PlannedFault>& plan, const robot::Description& robot,
                const Timeline& t, const JudgeOptions& o) {
  Judgement j;
  // Counters over controller lifetimes (in arrival order): a restarted controller counts from 0.
  const std::vector<StatusSample>& arrival = t.status;
  std::set<int64_t> sessions;
  StatusSample segment;  // the newest counters of the current controller run
  const auto add_segment = [&j](const StatusSample& last) {
    j.cycles += last.cycles, j.overruns += last.overruns, j.skipped_periods += last.skipped_periods;
  };
  for (std::size_t i = 0; i < arrival.size(); ++i) {
    if (i > 0 && arrival[i].cycles < arrival[i - 1].cycles) {
      add_segment(segment);
      ++j.controller_restarts;
    }
    segment = arrival[i];
    if (i > 0 && arrival[i - 1].mode == C::MODE_RUNNING && arrival[i].mode == C::MODE_HOLD)
      ++j.holds;
    if (arrival[i].mode == C::MODE_RUNNING) sessions.insert(arrival[i].session_id);
  }
  add_segment(segment);
  j.sessions = static_cast<int64_t>(sessions.size());

  // Each status is dated by the cycle it reports, not by its publication: the comms thread that
  // publishes it can be descheduled for hundreds of ms on this VM while the RT thread runs on.
  // A status after k cycles and d dropped deadlines of a controller run was made at start +
  // (k + d) periods (absolute deadlines: deadline_clock.hpp); start = min(utime - (k + d) x
  // period) over the run.
  std::vector<StatusSample> s = t.status;
  const double period_us = 1e6 / robot.rates.control_hz;
  const auto periods_us = [period_us](const StatusSample& x) {
    return static_cast<int64_t>(
        std::llround(static_cast<double>(x.cycles + x.skipped_periods) * period_us));
  };
  for (std::size_t i = 0; i < s.size();) {
    std::size_t end = i + 1;
    while (end < s.size() && s[end].cycles >= s[end - 1].cycles) ++end;
    // Locally (+-500 statuses, ~5 s): the reported count falls behind the RT loop's when the
    // comms thread stalls for seconds and its sample ring overflows.
    std::vector<int64_t> offset(end - i), local(end - i);
    for (std::size_t k = i; k < end; ++k) offset[k - i] = s[k].utime - periods_us(s[k]);
    for (std::size_t k = 0; k < offset.size(); ++k) {
      const std::size_t lo = k > 500 ? k - 500 : 0, hi = std::min(offset.size(), k + 501);
      local[k] = *std::min_element(offset.begin() + static_cast<std::ptrdiff_t>(lo),
                                   offset.begin() + static_cast<std::ptrdiff_t>(hi));
    }
    for (std::size_t k = i; k < end; ++k) s[k].utime = local[k - i] + periods_us(s[k]);
    i = end;
  }
  std::stable_sort(s.begin(), s.end(),
                   [](const StatusSample& a, const StatusSample& b) { return a.utime < b.utime; });
  std::vector<ObsSample> obs = t.obs;
  std::stable_sort(obs.begin(), obs.end(),
                   [](const ObsSample& a, const ObsSample& b) { return a.utime < b.utime; });

  std::vector<Episode> episodes = fault_episodes(s);
  std::vector<std::tuple<int, int64_t, int64_t>> excused;

  for (const PlannedFault& f : plan) {
    FaultVerdict v;
    v.fault = f;
    v.expected = expectation(f, robot);
    v.judged_within_ms = v.expected.deadline_ms + o.tolerance_ms;
    v.injected_utime = wall_time_of(t.sim_clock, f.at_s);
    if (!v.injected_utime) {
      v.observed = "not injected: the simulation never reached its time";
      j.faults.push_back(v);
      continue;
    }
    const int64_t t0 = *v.injected_utime;
    if (f.kind == "encoder_spike" || f.kind == "frame_corrupt") {
      std::vector<int> joints;
      if (f.kind == "encoder_spike") {
        joints.push_back(robot.joint_index(f.target).value_or(-1));
      } else {
        const int bus = robot.bus_index(f.target).value_or(-1);
        for (std::size_t k = 0; k < robot.joints.size(); ++k)
          if (f.target.empty() || robot.joints[k].bus_index == bus)
            joints.push_back(static_cast<int>(k));
      }
      const int64_t until = wall_time_of(t.sim_clock, cause_end_s(f)).value_or(INT64_MAX);
      for (int joint : joints) {
        excused.emplace_back(joint, t0,
                             until == INT64_MAX
                                 ? until
                                 : until + static_cast<int64_t>(o.spike_reading_margin_s * 1e6));
      }
    }
    const std::size_t at = first_at_or_after(s, t0);
    const StatusSample before = at > 0 ? s[at - 1] : StatusSample{};
    int64_t old_session = 0;
    for (std::size_t i = 0; i < at; ++i) old_session = std::max(old_session, s[i].session_id);
    const auto codes = static_cast<int64_t>(v.expected.codes);

    switch (v.expected.reaction) {
      case Reaction::Fault: {
        std::size_t hit = s.size();
        if (before.mode == C::MODE_FAULT && (before.fault_bits & codes) != 0) {
          v.masked = true;
          hit = at - 1;
          v.reaction_ms = 0;
          v.observed = "already in FAULT with " + code_names(before.fault_bits & codes) +
                       " latched by an earlier fault when injected";
        } else {
          // Up to 2 s after the injection; the first status after it is always looked at, however
          // late it came (the comms thread may publish none for seconds on a loaded VM).
          const int64_t look_until = t0 + 2'000'000;
          for (std::size_t i = at; i < s.size() && (i == at || s[i].utime <= look_until); ++i) {
            if (s[i].mode == C::MODE_FAULT && (s[i].fault_bits & codes) != 0) {
              hit = i;
              break;
            }
          }
          const int64_t cause_end = wall_time_of(t.sim_clock, cause_end_s(f)).value_or(INT64_MAX);
          bool left_fault = false;  // out of FAULT while the cause was active
          for (std::size_t i = at; i < s.size() && s[i].utime <= cause_end; ++i)
            left_fault = left_fault || s[i].mode != C::MODE_FAULT;
          // Injected while an earlier FAULT held the robot, and over before it was reset: the
          // reaction it asks for was already in place. Not for an encoder spike: the
          // plausibility check stays armed in FAULT (docs/safety.md "Leaving FAULT") and must
          // latch it.
          if (hit == s.size() && before.mode == C::MODE_FAULT && !left_fault &&
              f.kind != "encoder_spike") {
            v.masked = true;
            hit = at - 1;
            v.reaction_ms = 0;
            v.observed = "injected and over while already in FAULT (" +
                         code_names(before.fault_bits) + ") from an earlier fault: damping only";
          } else if (hit == s.size()) {
            const StatusSample& last = at < s.size() ? s[std::min(s.size() - 1, at + 200)] : before;
            v.observed = "no FAULT with " + code_names(codes) + " within 2 s (mode " +
                         msg::mode_name(last.mode) + ", faults " + code_names(last.fault_bits) +
                         ")";
          } else {
            // The reaction happened after the last status without it and by this one: it is late
            // only if a status after the deadline still shows it missing.
            v.reaction_ms = static_cast<double>(s[hit].utime - t0) / 1000.0;
            v.reaction_ms_at_least =
                hit > at ? static_cast<double>(s[hit - 1].utime - t0) / 1000.0 : 0.0;
            v.observed = "FAULT " + code_names(s[hit].fault_bits & ~before.fault_bits) +
                         (hit > at && v.reaction_ms - v.reaction_ms_at_least > 20
                              ? " between " + fmt("%.1f", v.reaction_ms_at_least) + " and "
                              : " by ") +
                         fmt("%.1f", v.reaction_ms) + " ms";
            if (f.kind == "encoder_spike" && before.mode == C::MODE_FAULT && left_fault) {
              // Spiked while an earlier FAULT re-seeded the spike history every cycle, and reset
              // while the offset lasted: the onset could not be seen, the jump back at the
              // spike's end is the first implausible step, so the deadline counts from there.
              v.judged_within_ms += static_cast<double>(cause_end - t0) / 1000.0;
              v.observed += " (spiked during an earlier FAULT: judged from the spike's end)";
            }
            if (Episode* e = episode_of(episodes, hit);
                e != nullptr && (e->first == hit || (s[e->first].fault_bits & codes) != 0)) {
              e->attributed = true;
            }
          }
        }
        if (hit < s.size()) {
          const std::size_t back = recovery_index(s, hit, old_session);
          if (back < s.size()) {
            v.recovery_s = static_cast<double>(s[back].utime - t0) / 1e6;
            v.recovered = v.recovery_s <= o.recovery_deadline_s;
            v.observed += "; reset_fault -> IDLE, new session RUNNING after " +
                          fmt("%.1f", v.recovery_s) + " s";
          } else {
            v.observed += "; not back in RUNNING by the end of the run";
          }
        }
        v.ok = hit < s.size() && v.reaction_ms_at_least <= v.judged_within_ms && v.recovered;
        break;
      }
      case Reaction::None: {
        const int64_t until =
            t0 + static_cast<int64_t>(v.expected.window_s * 1e6 + o.tolerance_ms * 1e3);
        // A FAULT in the window that a scheduling stall explains is not the fault's: it stays
        // unplanned, and the look goes on past it.
        std::size_t blamed = s.size();
        std::string stalls;
        int64_t prev_bits = before.fault_bits;
        for (std::size_t i = at; i < s.size() && s[i].utime <= until; ++i) {
          if ((s[i].fault_bits & codes & ~prev_bits) != 0) {
            const double late_ms = sim_late_ms_near(t.sim_clock, s[i].utime);
            if (!stall_explains(s[i].fault_bits, late_ms, robot)) {
              blamed = i;
              break;
            }
            stalls += "; FAULT " + code_names(s[i].fault_bits) + " after " +
                      fmt("%.1f", static_cast<double>(s[i].utime - t0) / 1000.0) +
                      " ms in a stall (sim_bridge " + fmt("%.1f", late_ms) +
                      " ms late), counted unplanned";
          }
          prev_bits = s[i].fault_bits;
        }
        if (blamed < s.size()) {
          v.reaction_ms = static_cast<double>(s[blamed].utime - t0) / 1000.0;
          v.observed = "FAULT " + code_names(s[blamed].fault_bits & codes) + " after " +
                       fmt("%.1f", v.reaction_ms) + " ms";
          if (Episode* e = episode_of(episodes, blamed)) e->attributed = true;
        } else {
          v.observed = "no " + code_names(codes) + (stalls.empty() ? "" : " but in stalls") +
                       " within " + fmt("%.1f", v.expected.window_s) + " s (mode " +
                       msg::mode_name(at < s.size() ? s[at].mode : before.mode) +
                       " at the injection)" + stalls;
          v.ok = true;
          v.recovered = true;
          v.recovery_s = 0;
        }
        break;
      }
      case Reaction::ObjectInvalid: {
        const auto o_at = static_cast<std::size_t>(
            std::lower_bound(obs.begin(), obs.end(), t0,
                             [](const ObsSample& a, int64_t x) { return a.utime < x; }) -
            obs.begin());
        std::size_t invalid = obs.size();
        for (std::size_t i = o_at; i < obs.size() && (i == o_at || obs[i].utime <= t0 + 2'000'000);
             ++i) {
          if (!obs[i].object_valid) {
            invalid = i;
            break;
          }
        }
        const int64_t cause_end = wall_time_of(t.sim_clock, cause_end_s(f)).value_or(INT64_MAX);
        if (invalid == obs.size()) {
          v.observed = "the object stayed valid in every observation for 2 s";
          break;
        }
        // Observations are stamped when published and computed then: late only if one published
        // after the deadline still said valid.
        v.reaction_ms = static_cast<double>(obs[invalid].utime - t0) / 1000.0;
        v.reaction_ms_at_least =
            invalid > o_at ? static_cast<double>(obs[invalid - 1].utime - t0) / 1000.0 : 0.0;
        v.observed = "object invalid in the observation at " + fmt("%.1f", v.reaction_ms) + " ms";
        for (std::size_t i = invalid; i < obs.size(); ++i) {
          if (obs[i].object_valid && obs[i].utime >= cause_end) {
            // Late only if an observation published more than 1 s after the dropout ended still
            // said invalid.
            const int64_t still_invalid = std::max(cause_end, obs[i - 1].utime);
            v.recovery_s = static_cast<double>(obs[i].utime - t0) / 1e6;
            v.recovered = static_cast<double>(still_invalid - t0) / 1e6 <= f.duration_s + 1.0;
            v.observed += "; valid again in the observation at " + fmt("%.2f", v.recovery_s) + " s";
            break;
          }
        }
        if (v.recovery_s < 0) v.observed += "; never valid again";
        v.ok = v.reaction_ms_at_least <= v.judged_within_ms && v.recovered;
        break;
      }
    }
    j.faults.push_back(v);
  }

  for (const Episode& e : episodes) {
    if (e.attributed) continue;
    const double late_ms = sim_late_ms_near(t.sim_clock, s[e.first].utime);
    UnplannedFault u{s[e.first].utime,
                     s[e.first].fault_bits,
                     e.latched,
                     false,
                     -1,
                     late_ms,
                     stall_explains(s[e.first].fault_bits, late_ms, robot),
                     false};
    int64_t old_session = 0;
    for (std::size_t i = 0; i <= e.first; ++i) old_session = std::max(old_session, s[i].session_id);
    const std::size_t back = recovery_index(s, e.first, old_session);
    if (back < s.size()) {
      u.recovery_s = static_cast<double>(s[back].utime - u.utime) / 1e6;
      u.recovered = u.recovery_s <= o.recovery_deadline_s;
    }
    // A FAULT too close to the end of the run to have been recovered by then is not held
    // against it; any other must be back in RUNNING within the recovery deadline.
    const bool too_late_to_judge =
        !u.recovered && back == s.size() &&
        static_cast<double>(s.back().utime - u.utime) / 1e6 < o.recovery_deadline_s;
    u.ok = u.recovered || too_late_to_judge;
    j.unplanned.push_back(u);
  }
  for (const LimitExcess& x : t.excesses) {
    bool excuse = false;
    for (const auto& [joint, from, to] : excused)
      excuse = excuse || (x.joint == joint && x.utime >= from && x.utime <= to);
    if (excuse) {
      ++j.excused_readings;
    } else {
      j.violations.push_back(x);
    }
  }
  return j;
}

}  // namespace mtrf::soak
