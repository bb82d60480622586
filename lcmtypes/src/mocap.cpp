#include "mtrf/msg/mocap.hpp"

#include "checker.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

mocap_t make_mocap(int32_t body_id) {
  mocap_t m{};
  m.body_id = body_id;
  m.quat[0] = 1.0;
  m.valid = 0;
  return m;
}

Verdict validate(const mocap_t& m, const Layout& /*layout*/) {
  detail::Checker c("mocap_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  c.at_least("body_id", m.body_id, int64_t{0});
  c.boolean("valid", m.valid);
  if (m.valid != 0) {
    c.finite_each("pos", m.pos);
    c.unit_quaternion("quat", m.quat);
  }
  return c.verdict();
}

template <>
const wire::Schema& schema_of<mocap_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1}, {"seq", Kind::i64, 1, -1},  {"body_id", Kind::i32, 1, -1},
      {"pos", Kind::f64, 3, -1},   {"quat", Kind::f64, 4, -1}, {"valid", Kind::boolean, 1, -1},
  };
  static const wire::Schema kSchema{"mocap_t", mocap_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
