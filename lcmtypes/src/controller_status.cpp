#include "mtrf/msg/controller_status.hpp"

#include "checker.hpp"
#include "modes.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

const char* mode_name(int8_t mode) {
  using S = controller_status_t;
  switch (mode) {
    case S::MODE_INIT: return "INIT";
    case S::MODE_IDLE: return "IDLE";
    case S::MODE_RUNNING: return "RUNNING";
    case S::MODE_HOLD: return "HOLD";
    case S::MODE_SAFE_IDLE: return "SAFE_IDLE";
    case S::MODE_FAULT: return "FAULT";
    case S::MODE_RECOVERING: return "RECOVERING";
    default: return "UNKNOWN";
  }
}

controller_status_t make_controller_status(const Layout& layout) {
  controller_status_t m{};
  m.mode = controller_status_t::MODE_INIT;
  m.action_age_us = -1;
  m.mocap_age_us = -1;
  m.worst_reply_age_us = -1;
  m.worst_reply_joint = -1;
  const auto n = layout.bus_names.size();
  m.n_buses = static_cast<int32_t>(n);
  m.bus_name = layout.bus_names;
  m.bus_state.assign(n, controller_status_t::BUS_DOWN);
  m.bus_frames_tx.assign(n, 0);
  m.bus_frames_rx.assign(n, 0);
  m.bus_errors.assign(n, 0);
  m.bus_load.assign(n, 0.0F);
  return m;
}

Verdict validate(const controller_status_t& m, const Layout& layout) {
  using S = controller_status_t;
  detail::Checker c("controller_status_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  detail::check_mode(c, "mode", m.mode);
  c.at_least("session_id", m.session_id, int64_t{0});
  c.at_least("action_age_us", m.action_age_us, int64_t{-1});
  c.at_least("mocap_age_us", m.mocap_age_us, int64_t{-1});
  c.at_least("worst_reply_age_us", m.worst_reply_age_us, int64_t{-1});
  if (m.worst_reply_joint < -1 || m.worst_reply_joint >= layout.n_joints) {
    c.fail("worst_reply_joint", std::to_string(m.worst_reply_joint),
           "must be -1 or a joint index below " + std::to_string(layout.n_joints));
  }
  c.at_least("cycles", m.cycles, int64_t{0});
  c.at_least("overruns", m.overruns, int64_t{0});
  c.at_least("skipped_periods", m.skipped_periods, int64_t{0});
  const struct {
    const char* name;
    float value;
  } stats[] = {{"period_mean_us", m.period_mean_us},
               {"period_p99_us", m.period_p99_us},
               {"period_max_us", m.period_max_us},
               {"wakeup_latency_mean_us", m.wakeup_latency_mean_us},
               {"wakeup_latency_p99_us", m.wakeup_latency_p99_us},
               {"wakeup_latency_max_us", m.wakeup_latency_max_us},
               {"compute_mean_us", m.compute_mean_us},
               {"compute_p99_us", m.compute_p99_us},
               {"compute_max_us", m.compute_max_us}};
  for (const auto& s : stats) {
    c.finite(s.name, s.value);
    c.at_least(s.name, static_cast<double>(s.value), 0.0);
  }
  c.size_equals("n_buses", m.n_buses, static_cast<int64_t>(layout.bus_names.size()),
                "buses in the robot description");
  c.vector_size("bus_name", m.bus_name.size(), m.n_buses, "n_buses");
  c.vector_size("bus_state", m.bus_state.size(), m.n_buses, "n_buses");
  c.vector_size("bus_frames_tx", m.bus_frames_tx.size(), m.n_buses, "n_buses");
  c.vector_size("bus_frames_rx", m.bus_frames_rx.size(), m.n_buses, "n_buses");
  c.vector_size("bus_errors", m.bus_errors.size(), m.n_buses, "n_buses");
  c.vector_size("bus_load", m.bus_load.size(), m.n_buses, "n_buses");
  for (std::size_t b = 0; b < m.bus_state.size() && !c.failed(); ++b) {
    const std::string at = detail::Checker::indexed("", b);
    c.one_of((std::string("bus_state").append(at)).c_str(), m.bus_state[b],
             {S::BUS_ERROR_ACTIVE, S::BUS_ERROR_PASSIVE, S::BUS_OFF, S::BUS_DOWN},
             "bus state (controller_status_t.BUS_*)");
    if (b < m.bus_name.size() && b < layout.bus_names.size() &&
        m.bus_name[b] != layout.bus_names[b]) {
      c.fail(std::string("bus_name").append(at), "'" + m.bus_name[b] + "'",
             "must be '" + layout.bus_names[b] + "' (robot description bus order)");
    }
    if (b < m.bus_load.size()) {
      c.finite((std::string("bus_load").append(at)).c_str(), m.bus_load[b]);
      c.at_least((std::string("bus_load").append(at)).c_str(), static_cast<double>(m.bus_load[b]),
                 0.0);
    }
    for (const auto* counts : {&m.bus_frames_tx, &m.bus_frames_rx, &m.bus_errors}) {
      if (b < counts->size()) c.at_least(("bus counter" + at).c_str(), (*counts)[b], int64_t{0});
    }
  }
  c.at_least("rejected_action", m.rejected_action, int64_t{0});
  c.at_least("rejected_command", m.rejected_command, int64_t{0});
  c.at_least("rejected_mocap", m.rejected_mocap, int64_t{0});
  const struct {
    const char* name;
    const int64_t* by_reason;
    int64_t total;
    const char* total_name;
  } by_reason[] = {{"rejected_action_by_reason", m.rejected_action_by_reason, m.rejected_action,
                    "rejected_action"},
                   {"rejected_command_by_reason", m.rejected_command_by_reason, m.rejected_command,
                    "rejected_command"}};
  for (const auto& r : by_reason) {
    int64_t sum = 0;
    for (std::size_t k = 0; k < kRejectReasons && !c.failed(); ++k) {
      c.at_least(detail::Checker::indexed(r.name, k).c_str(), r.by_reason[k], int64_t{0});
      sum += r.by_reason[k];
    }
    if (!c.failed() && sum != r.total) {
      c.fail(r.name, "sum " + std::to_string(sum),
             std::string("must equal ") + r.total_name + " (" + std::to_string(r.total) + ")");
    }
  }
  c.boolean("auth_enabled", m.auth_enabled);
  c.boolean("held_by_command", m.held_by_command);
  return c.verdict();
}

template <>
const wire::Schema& schema_of<controller_status_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},
      {"seq", Kind::i64, 1, -1},
      {"mode", Kind::i8, 1, -1},
      {"session_id", Kind::i64, 1, -1},
      {"fault_bits", Kind::i64, 1, -1},
      {"action_age_us", Kind::i64, 1, -1},
      {"mocap_age_us", Kind::i64, 1, -1},
      {"worst_reply_age_us", Kind::i64, 1, -1},
      {"worst_reply_joint", Kind::i32, 1, -1},
      {"cycles", Kind::i64, 1, -1},
      {"overruns", Kind::i64, 1, -1},
      {"skipped_periods", Kind::i64, 1, -1},
      {"period_mean_us", Kind::f32, 1, -1},
      {"period_p99_us", Kind::f32, 1, -1},
      {"period_max_us", Kind::f32, 1, -1},
      {"wakeup_latency_mean_us", Kind::f32, 1, -1},
      {"wakeup_latency_p99_us", Kind::f32, 1, -1},
      {"wakeup_latency_max_us", Kind::f32, 1, -1},
      {"compute_mean_us", Kind::f32, 1, -1},
      {"compute_p99_us", Kind::f32, 1, -1},
      {"compute_max_us", Kind::f32, 1, -1},
      {"n_buses", Kind::i32, 1, -1},
      {"bus_name", Kind::string, 0, 21},
      {"bus_state", Kind::i8, 0, 21},
      {"bus_frames_tx", Kind::i64, 0, 21},
      {"bus_frames_rx", Kind::i64, 0, 21},
      {"bus_errors", Kind::i64, 0, 21},
      {"bus_load", Kind::f32, 0, 21},
      {"rejected_action", Kind::i64, 1, -1},
      {"rejected_command", Kind::i64, 1, -1},
      {"rejected_mocap", Kind::i64, 1, -1},
      {"rejected_action_by_reason", Kind::i64, kRejectReasons, -1},
      {"rejected_command_by_reason", Kind::i64, kRejectReasons, -1},
      {"last_reject_reason", Kind::string, 1, -1},
      {"auth_enabled", Kind::boolean, 1, -1},
      {"held_by_command", Kind::boolean, 1, -1},
      {"attention", Kind::string, 1, -1},
      {"reset_blocked", Kind::string, 1, -1},
  };
  static const wire::Schema kSchema{"controller_status_t", controller_status_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
