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

namespace {

// Every safety code: its name (docs/safety.md) and, for a cause no controller leaves by itself,
// what a person must do.
struct CodeInfo {
  int16_t code;
  const char* name;
  const char* persons_action;  // nullptr: the controller or the host's policy leaves it
};

using E = safety_event_t;
constexpr CodeInfo kCodes[] = {
    {E::CODE_POSITION_SOFT_LIMIT, "position_soft_limit", nullptr},
    {E::CODE_POSITION_HARD_LIMIT, "position_hard_limit",
     "bring the joint back inside its range and check why it left it"},
    {E::CODE_VELOCITY_LIMIT, "velocity_limit", nullptr},
    {E::CODE_TORQUE_CLAMP, "torque_clamp", nullptr},
    {E::CODE_TORQUE_RATE_CLAMP, "torque_rate_clamp", nullptr},
    {E::CODE_TEMPERATURE, "temperature", "let the motor cool and find why it overheated"},
    {E::CODE_WORKSPACE, "workspace", nullptr},
    {E::CODE_ACTION_TIMEOUT, "action_timeout", nullptr},
    {E::CODE_ACTION_LOST, "action_lost", nullptr},
    {E::CODE_REPLY_TIMEOUT, "reply_timeout", nullptr},
    {E::CODE_DEADLINE_MISS, "deadline_miss", nullptr},
    {E::CODE_ESTOP, "estop", "release the e-stop and reset the fault"},
    {E::CODE_MOTOR_FAULT, "motor_fault", "check the motor's driver, encoder and supply"},
    {E::CODE_BUS_OFF, "bus_off", "check the bus wiring and termination"},
    {E::CODE_MOCAP_STALE, "mocap_stale", nullptr},
    {E::CODE_MESSAGE_REJECTED, "message_rejected", nullptr},
    {E::CODE_ENCODER_SPIKE, "encoder_spike", "check the joint's encoder and its cable"},
    {E::CODE_HOMING_TIMEOUT, "homing_timeout",
     "free the joint from what blocks it and reset the fault"},
};

const CodeInfo* find_code(int16_t code) {
  for (const CodeInfo& c : kCodes)
    if (c.code == code) return &c;
  return nullptr;
}

}  // namespace

const char* safety_code_name(int16_t code) {
  const CodeInfo* c = find_code(code);
  return c != nullptr ? c->name : "unknown";
}

const char* persons_action(int16_t code) {
  const CodeInfo* c = find_code(code);
  return c != nullptr ? c->persons_action : nullptr;
}

Verdict validate(const safety_event_t& m, const Layout& layout) {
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
