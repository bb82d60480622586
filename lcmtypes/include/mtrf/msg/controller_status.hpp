#pragma once
// controller_status_t (<robot>/CTRL_STATUS): construction and validation.

#include <mtrf/controller_status_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// Length of rejected_{action,command}_by_reason (controller_status_t.REJECT_* index them).
inline constexpr std::size_t kRejectReasons = 5;
static_assert(controller_status_t::REJECT_NO_SESSION + 1 == kRejectReasons,
              "one count per REJECT_* reason");

// The name of a controller_status_t.MODE_* value ("INIT", ..., "RECOVERING"), as docs/safety.md
// writes it; "UNKNOWN" for any other value.
const char* mode_name(int8_t mode);

// A controller_status_t with the per-bus arrays sized and named from layout.bus_names, every
// age -1, mode INIT, no rejections, auth_enabled 0 (the sender sets it).
controller_status_t make_controller_status(const Layout& layout);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const controller_status_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<controller_status_t>();

}  // namespace mtrf::msg
