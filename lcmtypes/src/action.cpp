#include "mtrf/msg/action.hpp"

#include "checker.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

action_t make_action(const Layout& layout) {
  action_t m{};
  m.n_hand = layout.n_hand_joints;
  m.hand_q_target.assign(static_cast<std::size_t>(layout.n_hand_joints), 0.0);
  m.ee_quat_target[0] = 1.0;
  m.enable_mask = layout.n_action_groups >= 31 ? -1 : (1 << layout.n_action_groups) - 1;
  return m;
}

Verdict validate(const action_t& m, const Layout& layout) {
  detail::Checker c("action_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  c.at_least("session_id", m.session_id, int64_t{1});
  c.at_least("obs_step", m.obs_step, int64_t{0});
  c.at_least("task_id", m.task_id, int64_t{0});
  c.size_equals("n_hand", m.n_hand, layout.n_hand_joints, "hand joints in the robot description");
  c.vector_size("hand_q_target", m.hand_q_target.size(), m.n_hand, "n_hand");
  c.finite_each("hand_q_target", m.hand_q_target);
  c.finite_each("ee_pos_target", m.ee_pos_target);
  c.unit_quaternion("ee_quat_target", m.ee_quat_target);
  const int64_t mask = static_cast<uint32_t>(m.enable_mask);
  const int64_t known =
      layout.n_action_groups >= 32 ? 0xFFFFFFFFLL : (int64_t{1} << layout.n_action_groups) - 1;
  if ((mask & ~known) != 0) {
    c.fail("enable_mask", std::to_string(m.enable_mask),
           "sets bits beyond the " + std::to_string(layout.n_action_groups) + " action groups");
  }
  return c.verdict();
}

template <>
const wire::Schema& schema_of<action_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},          {"seq", Kind::i64, 1, -1},
      {"session_id", Kind::i64, 1, -1},     {"obs_step", Kind::i64, 1, -1},
      {"task_id", Kind::i32, 1, -1},        {"n_hand", Kind::i32, 1, -1},
      {"hand_q_target", Kind::f64, 0, 5},   {"ee_pos_target", Kind::f64, 3, -1},
      {"ee_quat_target", Kind::f64, 4, -1}, {"enable_mask", Kind::i32, 1, -1},
      {"auth_tag", Kind::byte, 32, -1},
  };
  static const wire::Schema kSchema{"action_t", action_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
