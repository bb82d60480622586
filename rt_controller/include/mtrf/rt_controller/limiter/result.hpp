// Result codes of mtrf::rt::Limiter::update_rt(): one enum, explicit values, errors negative.
// A real-time caller can switch on it; on any error the output was not written.
#pragma once

namespace mtrf::rt {

enum class LimiterResult : int {
  Working = 0,   // the setpoint moved one period along the trajectory; call again next cycle
  Finished = 1,  // every joint is at its target position at rest (v = a = 0) and is held there
  ErrorInvalidInput = -1,        // a value is NaN/Inf, or a vector's size differs from dofs()
  ErrorInvalidLimits = -2,       // a max velocity/acceleration/jerk is not finite and > 0
  ErrorInvalidDeltaTime = -3,    // the control period is not finite and > 0
  ErrorStateOutsideLimits = -4,  // |current acceleration| > max acceleration (beyond 1e-9 rel.)
};

// True for the negative (error) codes.
constexpr bool is_error(LimiterResult r) noexcept {
  return static_cast<int>(r) < 0;
}

}  // namespace mtrf::rt
