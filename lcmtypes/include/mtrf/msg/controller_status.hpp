#pragma once
// controller_status_t (<robot>/CTRL_STATUS): construction and validation.

#include <mtrf/controller_status_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A controller_status_t with the per-bus arrays sized and named from layout.bus_names, every
// age -1, mode INIT.
controller_status_t make_controller_status(const Layout& layout);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const controller_status_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<controller_status_t>();

}  // namespace mtrf::msg
