#pragma once
// observation_t (<robot>/OBS): construction and validation.

#include <mtrf/observation_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// An observation_t sized to layout.n_joints, identity quaternions, object invalid (age -1),
// action_seq_applied -1, mode INIT.
observation_t make_observation(const Layout& layout);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const observation_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<observation_t>();

}  // namespace mtrf::msg
