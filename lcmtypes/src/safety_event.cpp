#include "mtrf/msg/safety_event.hpp"

#include "checker.hpp"
#include "modes.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

safety_event_t make_safety_event(int16_t code, int32_t joint) {
  safety_event_t m{};
  m.code = code;
  m.joint = joint;
  m.reaction = safety_event_t::REACTION_NONE;
  m.active = 1;
  return m;
}

const char* safety_code_name(int16_t code) {
  using E = safety_event_t;
  switch (code) {
    case E::CODE_POSITION_SOFT_LIMIT: return "position_soft_limit";
    case E::CODE_POSITION_HARD_LIMIT: return "position_hard_limit";
    case E::CODE_VELOCITY_LIMIT: return "velocity_limit";
    case E::CODE_TORQUE_CLAMP: return "torque_clamp";
    case E::CODE_TORQUE_RATE_CLAMP: return "torque_rate_clamp";
    case E::CODE_TEMPERATURE: return "temperature";
    case E::CODE_WORKSPACE: return "workspace";
    case E::CODE_ACTION_TIMEOUT: return "action_timeout";
    case E::CODE_ACTION_LOST: return "action_lost";
    case E::CODE_REPLY_TIMEOUT: return "reply_timeout";
    case E::CODE_DEADLINE_MISS: return "deadline_miss";
    case E::CODE_ESTOP: return "estop";
    case E::CODE_MOTOR_FAULT: return "motor_fault";
    case E::CODE_BUS_OFF: return "bus_off";
    case E::CODE_MOCAP_STALE: return "mocap_stale";
    case E::CODE_MESSAGE_REJECTED: return "message_rejected";
    case E::CODE_ENCODER_SPIKE: return "encoder_spike";
    case E::CODE_HOMING_TIMEOUT: return "homing_timeout";
    default: return "unknown";
  }
}

const char* persons_action(int16_t code) {
  using E = safety_event_t;
  switch (code) {
    case E::CODE_ESTOP: return "release the e-stop and reset the fault";
    case E::CODE_TEMPERATURE: return "let the motor cool and find why it overheated";
    case E::CODE_ENCODER_SPIKE: return "check the joint's encoder and its cable";
    case E::CODE_BUS_OFF: return "check the bus wiring and termination";
    case E::CODE_MOTOR_FAULT: return "check the motor's driver, encoder and supply";
    case E::CODE_POSITION_HARD_LIMIT:
      return "bring the joint back inside its range and check why it left it";
    case E::CODE_HOMING_TIMEOUT: return "free the joint from what blocks it and reset the fault";
    default: return nullptr;
  }
}

Verdict validate(const safety_event_t& m, const Layout& layout) {
  using E = safety_event_t;
  detail::Checker c("safety_event_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  if (std::string(safety_code_name(m.code)) == "unknown") {
    c.fail("code", std::to_string(m.code), "unknown safety code (safety_event_t.CODE_*)");
  }
  if (m.joint < -1 || m.joint >= layout.n_joints) {
    c.fail("joint", std::to_string(m.joint),
           "must be -1 or a joint index below " + std::to_string(layout.n_joints));
  }
  // `measured` may be NaN: a non-finite measurement is itself a reason for an event.
  if (std::isinf(m.limit) || std::isnan(m.limit))
    c.fail("limit", detail::Checker::str(m.limit), "must be finite");
  c.one_of("reaction", m.reaction,
           {E::REACTION_NONE, E::REACTION_CLAMP, E::REACTION_HOLD, E::REACTION_SAFE_IDLE,
            E::REACTION_FAULT},
           "reaction (safety_event_t.REACTION_*)");
  detail::check_mode(c, "mode_before", m.mode_before);
  detail::check_mode(c, "mode_after", m.mode_after);
  c.boolean("active", m.active);
  return c.verdict();
}

template <>
const wire::Schema& schema_of<safety_event_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},     {"seq", Kind::i64, 1, -1},
      {"code", Kind::i16, 1, -1},      {"joint", Kind::i32, 1, -1},
      {"measured", Kind::f64, 1, -1},  {"limit", Kind::f64, 1, -1},
      {"reaction", Kind::i8, 1, -1},   {"mode_before", Kind::i8, 1, -1},
      {"mode_after", Kind::i8, 1, -1}, {"active", Kind::boolean, 1, -1},
      {"detail", Kind::string, 1, -1},
  };
  static const wire::Schema kSchema{"safety_event_t", safety_event_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
