#pragma once
// sim_command_t (<robot>/SIM_COMMAND): construction and validation. set_state arrays are
// checked against layout.sim_nq / sim_nv when those are non-zero.

#include <mtrf/sim_command_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A sim_command_t with the given verb, no fault, empty state arrays.
sim_command_t make_sim_command(int8_t verb);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const sim_command_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<sim_command_t>();

}  // namespace mtrf::msg
