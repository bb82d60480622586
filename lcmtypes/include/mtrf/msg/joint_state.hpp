#pragma once
// joint_state_t (<robot>/STATE): construction and validation.

#include <mtrf/joint_state_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A joint_state_t with every array sized to layout.n_joints, zero-filled, mode INIT.
joint_state_t make_joint_state(const Layout& layout);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const joint_state_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<joint_state_t>();

}  // namespace mtrf::msg
