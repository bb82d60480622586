#pragma once
// safety_event_t (<robot>/SAFETY_EVENT): construction and validation.

#include <mtrf/safety_event_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A safety_event_t for `code` on `joint` (-1: none) with reaction NONE and active true.
safety_event_t make_safety_event(int16_t code, int32_t joint);

// Short stable name of a safety code ("velocity_limit"), or "unknown".
const char* safety_code_name(int16_t code);

// What a person must do about a latched code that neither the controller nor the host clears by
// itself (e-stop, temperature, encoder spike, bus-off, motor driver fault, hard limit); nullptr
// for the others. A motor_fault of only COMMAND_TIMEOUT / DISABLED bits is not a person's
// (the controller re-enables such motors).
const char* persons_action(int16_t code);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const safety_event_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<safety_event_t>();

}  // namespace mtrf::msg
