#include "mtrf/msg/observation.hpp"

#include "checker.hpp"
#include "modes.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

observation_t make_observation(const Layout& layout) {
  observation_t m{};
  m.action_seq_applied = -1;
  m.mode = controller_status_t::MODE_INIT;
  m.n_joints = layout.n_joints;
  m.q.assign(static_cast<std::size_t>(layout.n_joints), 0.0);
  m.qd.assign(static_cast<std::size_t>(layout.n_joints), 0.0);
  m.ee_quat[0] = 1.0;
  m.object_valid = 0;
  m.object_age_us = -1;
  m.object_quat[0] = 1.0;
  return m;
}

Verdict validate(const observation_t& m, const Layout& layout) {
  detail::Checker c("observation_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  c.at_least("session_id", m.session_id, int64_t{0});
  c.at_least("step", m.step, int64_t{0});
  c.at_least("action_seq_applied", m.action_seq_applied, int64_t{-1});
  detail::check_mode(c, "mode", m.mode);
  c.boolean("held_by_command", m.held_by_command);
  c.size_equals("n_joints", m.n_joints, layout.n_joints, "joints in the robot description");
  c.vector_size("q", m.q.size(), m.n_joints, "n_joints");
  c.vector_size("qd", m.qd.size(), m.n_joints, "n_joints");
  c.finite_each("q", m.q);
  c.finite_each("qd", m.qd);
  c.finite_each("ee_pos", m.ee_pos);
  c.unit_quaternion("ee_quat", m.ee_quat);
  c.boolean("object_valid", m.object_valid);
  c.at_least("object_age_us", m.object_age_us, int64_t{-1});
  if (m.object_valid != 0) {
    // An invalid object pose carries no meaning and is not checked.
    c.finite_each("object_pos", m.object_pos);
    c.unit_quaternion("object_quat", m.object_quat);
  }
  return c.verdict();
}

template <>
const wire::Schema& schema_of<observation_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},
      {"seq", Kind::i64, 1, -1},
      {"session_id", Kind::i64, 1, -1},
      {"step", Kind::i64, 1, -1},
      {"action_seq_applied", Kind::i64, 1, -1},
      {"mode", Kind::i8, 1, -1},
      {"fault_bits", Kind::i64, 1, -1},
      {"held_by_command", Kind::boolean, 1, -1},
      {"n_joints", Kind::i32, 1, -1},
      {"q", Kind::f64, 0, 8},
      {"qd", Kind::f64, 0, 8},
      {"ee_pos", Kind::f64, 3, -1},
      {"ee_quat", Kind::f64, 4, -1},
      {"object_valid", Kind::boolean, 1, -1},
      {"object_age_us", Kind::i64, 1, -1},
      {"object_pos", Kind::f64, 3, -1},
      {"object_quat", Kind::f64, 4, -1},
  };
  static const wire::Schema kSchema{"observation_t", observation_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
