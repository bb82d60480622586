#pragma once
// mocap_t (<robot>/MOCAP): construction and validation.

#include <mtrf/mocap_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A mocap_t for `body_id`, identity orientation, invalid.
mocap_t make_mocap(int32_t body_id);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const mocap_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<mocap_t>();

}  // namespace mtrf::msg
