#include "mtrf/msg/command.hpp"

#include "checker.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

command_t make_command(int8_t verb, int64_t session_id) {
  command_t m{};
  m.verb = verb;
  m.session_id = session_id;
  return m;
}

Verdict validate(const command_t& m, const Layout& /*layout*/) {
  using C = command_t;
  detail::Checker c("command_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  c.one_of("verb", m.verb,
           {C::VERB_START_SESSION, C::VERB_RESUME, C::VERB_HOLD, C::VERB_RESET_FAULT, C::VERB_ESTOP,
            C::VERB_SHUTDOWN},
           "verb (command_t.VERB_*)");
  // A new session needs an id; the other verbs may name session 0 (operator, no session).
  c.at_least("session_id", m.session_id, int64_t{m.verb == C::VERB_START_SESSION ? 1 : 0});
  return c.verdict();
}

template <>
const wire::Schema& schema_of<command_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},      {"seq", Kind::i64, 1, -1},
      {"session_id", Kind::i64, 1, -1}, {"verb", Kind::i8, 1, -1},
      {"auth_tag", Kind::byte, 32, -1},
  };
  static const wire::Schema kSchema{"command_t", command_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
