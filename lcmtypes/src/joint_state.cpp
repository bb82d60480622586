#include "mtrf/msg/joint_state.hpp"

#include <mtrf/controller_status_t.hpp>

#include "checker.hpp"
#include "modes.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

joint_state_t make_joint_state(const Layout& layout) {
  joint_state_t m{};
  m.mode = controller_status_t::MODE_INIT;
  m.joint_names_hash = layout.joint_names_hash;
  m.n_joints = layout.n_joints;
  const auto n = static_cast<std::size_t>(layout.n_joints);
  m.q.assign(n, 0.0);
  m.qd.assign(n, 0.0);
  m.tau.assign(n, 0.0);
  m.temperature.assign(n, 0.0F);
  return m;
}

Verdict validate(const joint_state_t& m, const Layout& layout) {
  detail::Checker c("joint_state_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  detail::check_mode(c, "mode", m.mode);
  c.size_equals("n_joints", m.n_joints, layout.n_joints, "joints in the robot description");
  if (m.joint_names_hash != layout.joint_names_hash) {
    c.fail("joint_names_hash", std::to_string(m.joint_names_hash),
           "does not match the robot description (" + std::to_string(layout.joint_names_hash) +
               "): sender uses another joint order");
  }
  c.vector_size("q", m.q.size(), m.n_joints, "n_joints");
  c.vector_size("qd", m.qd.size(), m.n_joints, "n_joints");
  c.vector_size("tau", m.tau.size(), m.n_joints, "n_joints");
  c.vector_size("temperature", m.temperature.size(), m.n_joints, "n_joints");
  c.finite_each("q", m.q);
  c.finite_each("qd", m.qd);
  c.finite_each("tau", m.tau);
  c.finite_each("temperature", m.temperature);
  return c.verdict();
}

template <>
const wire::Schema& schema_of<joint_state_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},      {"seq", Kind::i64, 1, -1},
      {"mode", Kind::i8, 1, -1},        {"joint_names_hash", Kind::i64, 1, -1},
      {"n_joints", Kind::i32, 1, -1},   {"q", Kind::f64, 0, 4},
      {"qd", Kind::f64, 0, 4},          {"tau", Kind::f64, 0, 4},
      {"temperature", Kind::f32, 0, 4},
  };
  static const wire::Schema kSchema{"joint_state_t", joint_state_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
