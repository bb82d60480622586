#pragma once
// command_t (<robot>/COMMAND): construction and validation.

#include <mtrf/command_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A command_t with the given verb and session, zero auth tag.
command_t make_command(int8_t verb, int64_t session_id);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const command_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<command_t>();

}  // namespace mtrf::msg
