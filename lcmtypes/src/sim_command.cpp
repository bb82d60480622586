#include "mtrf/msg/sim_command.hpp"

#include "checker.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

sim_command_t make_sim_command(int8_t verb) {
  sim_command_t m{};
  m.verb = verb;
  m.fault = sim_command_t::FAULT_ALL;
  return m;
}

Verdict validate(const sim_command_t& m, const Layout& layout) {
  using S = sim_command_t;
  detail::Checker c("sim_command_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  c.one_of(
      "verb", m.verb,
      {S::VERB_SET_STATE, S::VERB_INJECT_FAULT, S::VERB_CLEAR_FAULT, S::VERB_PAUSE, S::VERB_RESUME},
      "verb (sim_command_t.VERB_*)");
  c.one_of("fault", m.fault,
           {S::FAULT_ALL, S::FAULT_FRAME_DROP, S::FAULT_FRAME_DELAY, S::FAULT_FRAME_CORRUPT,
            S::FAULT_BUS_OFF, S::FAULT_MOTOR_FAULT, S::FAULT_ENCODER_SPIKE, S::FAULT_MOCAP_DROPOUT,
            S::FAULT_ESTOP, S::FAULT_OBJECT_PUSH},
           "fault (sim_command_t.FAULT_*)");
  c.finite("value", m.value);
  c.finite("duration_s", m.duration_s);
  c.at_least("duration_s", m.duration_s, 0.0);
  if (m.verb == S::VERB_INJECT_FAULT) {
    if (m.fault == S::FAULT_ALL) c.fail("fault", "0 (all)", "inject_fault needs one fault kind");
    if (m.fault == S::FAULT_FRAME_DROP || m.fault == S::FAULT_FRAME_CORRUPT) {
      c.in_range("value", m.value, 0.0, 1.0);
    }
    if (m.fault == S::FAULT_FRAME_DELAY || m.fault == S::FAULT_OBJECT_PUSH) {
      c.at_least("value", m.value, 0.0);
    }
  }
  c.vector_size("qpos", m.qpos.size(), m.n_qpos, "n_qpos");
  c.vector_size("qvel", m.qvel.size(), m.n_qvel, "n_qvel");
  c.finite_each("qpos", m.qpos);
  c.finite_each("qvel", m.qvel);
  if (m.verb == S::VERB_SET_STATE) {
    if (layout.sim_nq > 0) c.size_equals("n_qpos", m.n_qpos, layout.sim_nq, "MuJoCo nq");
    if (layout.sim_nv > 0) c.size_equals("n_qvel", m.n_qvel, layout.sim_nv, "MuJoCo nv");
    c.at_least("n_qpos", m.n_qpos, int64_t{1});
  }
  return c.verdict();
}

template <>
const wire::Schema& schema_of<sim_command_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},      {"seq", Kind::i64, 1, -1},
      {"verb", Kind::i8, 1, -1},        {"fault", Kind::i8, 1, -1},
      {"target", Kind::string, 1, -1},  {"value", Kind::f64, 1, -1},
      {"duration_s", Kind::f64, 1, -1}, {"n_qpos", Kind::i32, 1, -1},
      {"qpos", Kind::f64, 0, 7},        {"n_qvel", Kind::i32, 1, -1},
      {"qvel", Kind::f64, 0, 9},
  };
  static const wire::Schema kSchema{"sim_command_t", sim_command_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
