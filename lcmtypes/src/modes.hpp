#pragma once
// Internal: enum checks shared by several validators.

#include <mtrf/controller_status_t.hpp>

#include "checker.hpp"

namespace mtrf::msg::detail {

inline void check_mode(Checker& c, const char* field, int8_t mode) {
  using S = controller_status_t;
  c.one_of(field, mode,
           {S::MODE_INIT, S::MODE_IDLE, S::MODE_RUNNING, S::MODE_HOLD, S::MODE_SAFE_IDLE,
            S::MODE_FAULT, S::MODE_RECOVERING},
           "controller mode (controller_status_t.MODE_*)");
}

}  // namespace mtrf::msg::detail
