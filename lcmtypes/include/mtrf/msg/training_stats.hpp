#pragma once
// training_stats_t (<robot>/TRAINING): construction and validation.

#include <mtrf/training_stats_t.hpp>

#include "mtrf/msg/decode.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg {

// A training_stats_t with one entry per task name, losses NaN (not trained yet).
training_stats_t make_training_stats(const std::vector<std::string>& task_names);

// Checks sizes against `layout`, that every value is finite where the contract says so, that
// enums are known and that the fields obey docs/messages.md. Returns the first broken rule.
Verdict validate(const training_stats_t& m, const Layout& layout);

template <>
const wire::Schema& schema_of<training_stats_t>();

}  // namespace mtrf::msg
