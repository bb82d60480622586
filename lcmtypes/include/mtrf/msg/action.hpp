#pragma once
// action_t (<robot>/ACTION): construction and validation. Authentication (auth_tag) and
// replay protection are checked by the receiver's session logic, not here.

#include <mtrf/action_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// An action_t sized to layout.n_hand_joints, identity orientation target, every group enabled,
// zero auth tag.
action_t make_action(const Layout& layout);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const action_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<action_t>();

}  // namespace mtrf::msg
