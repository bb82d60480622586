#include "mtrf/host/fault_policy.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mtrf/host/family/family_config.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/msg/safety_event.hpp"

namespace mtrf::host {
namespace {

using E = safety_event_t;

// docs/can_protocol.md §7: COMMAND_TIMEOUT (bit 3) and DISABLED (bit 7), the motor bits that
// say nothing is wrong with the drive (tests/host_learner checks them against hw::protocol).
constexpr uint8_t kCommandTimeoutOrOff = (1u << 3) | (1u << 7);
constexpr int kCodes = 64;  // bits of controller_status_t.fault_bits

// Codes that need a person (msg::persons_action) are never reset by the host and refused in
// reset_codes; for any other code outside the reset list the person must look at the robot.
const char* persons_action(int16_t code) {
  const char* action = msg::persons_action(code);
  return action != nullptr ? action : "look at the robot";
}

}  // namespace

FaultPolicy FaultPolicy::load(const std::string& path) {
  FamilyConfig c(path);
  return read(c);
}

FaultPolicy FaultPolicy::from_string(const std::string& text, const std::string& source_name) {
  FamilyConfig c = FamilyConfig::from_string(text, source_name);
  return read(c);
}

FaultPolicy FaultPolicy::read(FamilyConfig& c) {
  FaultPolicy p;
  p.source_ = c.source();
  c.check_keys("", {"reset_codes", "budget", "backoff", "simulated_operator"});
  // A soak in simulation has no person at the robot: its harness plays the operator and may
  // let the host reset the person's codes too. Never on a robot.
  const bool simulated_operator =
      c.has("simulated_operator") && c.text("simulated_operator") == "true";
  for (const std::string& name : c.texts("reset_codes")) {
    if (name == "motor_command_timeout") {
      p.motor_command_timeout_ = true;
      continue;
    }
    int16_t code = -1;
    for (int16_t k = 0; k < kCodes && code < 0; ++k)
      if (name == msg::safety_code_name(k)) code = k;
    if (code < 0) {
      c.fail("reset_codes", name, "not a fault code of docs/safety.md (or motor_command_timeout)");
      continue;
    }
    if (msg::persons_action(code) != nullptr && !simulated_operator) {
      c.fail(
          "reset_codes", name,
          "needs a person (" + std::string(persons_action(code)) + "): the host never resets it");
      continue;
    }
    p.reset_mask_ |= uint64_t{1} << code;
  }
  p.budget_resets_ = static_cast<int>(c.integer("budget.resets", 0, 100000));
  p.window_s_ = c.number("budget.window_s", 1.0, 7.0 * 24 * 3600);
  p.first_s_ = c.number("backoff.first_s", 0.0, 3600.0);
  p.max_s_ = c.number("backoff.max_s", 0.0, 3600.0);
  if (p.max_s_ < p.first_s_) {
    c.fail("backoff.max_s", std::to_string(p.max_s_), "must be >= backoff.first_s");
  }
  c.check_keys("budget", {"resets", "window_s"});
  c.check_keys("backoff", {"first_s", "max_s"});
  c.finish();
  return p;
}

FaultPolicy FaultPolicy::stop_always() {
  FaultPolicy p;
  p.source_ = "--stop-on-fault";
  p.waits_for_person_ = false;
  return p;
}

FaultVerdict FaultPolicy::judge(int64_t fault_bits, uint8_t motor_bits) const {
  FaultVerdict v;
  std::string needs;
  for (int16_t k = 0; k < kCodes; ++k) {
    if ((static_cast<uint64_t>(fault_bits) & (uint64_t{1} << k)) == 0) continue;
    bool resettable = (reset_mask_ & (uint64_t{1} << k)) != 0;
    if (k == E::CODE_MOTOR_FAULT && !resettable)
      resettable = motor_command_timeout_ && (motor_bits & ~kCommandTimeoutOrOff) == 0;
    if (resettable) continue;
    if (!needs.empty()) needs += "; ";
    needs += std::string(msg::safety_code_name(k)) + ": " + persons_action(k);
  }
  if (needs.empty() && fault_bits != 0) {
    v.reset = true;
    return v;
  }
  v.why = needs.empty() ? "no latched cause reported" : needs;
  v.why += " (not reset by the host: fault policy " + source_ + ")";
  return v;
}

int FaultPolicy::resets_in_window(Clock::time_point now) const {
  const auto window = std::chrono::duration<double>(window_s_);
  return static_cast<int>(std::count_if(resets_.begin(), resets_.end(),
                                        [&](Clock::time_point t) { return now - t < window; }));
}

bool FaultPolicy::spend(Clock::time_point now) {
  const auto window = std::chrono::duration<double>(window_s_);
  while (!resets_.empty() && now - resets_.front() >= window) resets_.pop_front();
  if (static_cast<int>(resets_.size()) >= budget_resets_) return false;
  resets_.push_back(now);
  return true;
}

std::chrono::milliseconds FaultPolicy::delay(Clock::time_point now) const {
  const int before = resets_in_window(now);
  const double s = std::min(max_s_, first_s_ * std::pow(2.0, std::min(before, 30)));
  return std::chrono::milliseconds(static_cast<int64_t>(std::llround(s * 1000.0)));
}

void ResetDeadline::observe(int64_t cycles, Clock::time_point now) {
  if (cycles < 0 || cycles == seen_) return;
  if (from_ < 0 || cycles < seen_) from_ = cycles;
  seen_ = cycles;
  heard_at_ = now;
}

}  // namespace mtrf::host
