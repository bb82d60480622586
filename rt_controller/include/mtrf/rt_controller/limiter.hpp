// Online jerk-limited, time-synchronised trajectory limiter for the RT thread (docs/design.md §6).
//
// Each cycle the caller passes the current setpoint (p, v, a), the target position and the
// per-joint limits; update_rt() moves the setpoint one control period along a trajectory that
//   - keeps |v| <= max_velocity, |a| <= max_acceleration, |jerk| <= max_jerk at every instant
//     (so also the per-cycle finite differences), SI units: rad, rad/s, rad/s^2, rad/s^3,
//   - ends at the target at rest (v = a = 0), all joints arriving at the same instant: the duration
//     of the slowest joint, the others stretched by lowering their cruise velocity (exception: a
//     joint whose time-optimal stop ends exactly on its target cannot be stretched without
//     overshooting; it brakes and holds, arriving earlier),
//   - is time-optimal for motions from rest (the seven-phase S-curve), see docs/limiter.md,
//   - starts from the current (p, v, a), so a target changing mid-motion causes no jump in p, v, a.
// The trajectory is cached: if the target and limits are unchanged and the current state equals
// the previous output (the caller feeds the output back), the call only evaluates the cached
// polynomials. Any other change re-plans from the given current state.
//
// Moving starts: a current state whose velocity cannot be kept within max_velocity (|v0| > V, or
// v0 + a0|a0|/(2J) beyond +-V: the acceleration cannot be brought to zero in time) is accepted and
// braked time-optimally (jerk against a0 first); the velocity then exceeds V only during that
// first phase and by no more than the physically unavoidable amount. A state produced by this
// limiter never needs it.
//
// Real-time contract: update_rt() is noexcept, does not allocate, lock or do I/O, and its work is
// bounded (a few bracketed root searches of at most 100 evaluations per joint). The Dynamic
// variant allocates only in its constructor and resize(). stopping_positions_rt() is RT-safe too.
// The control period is fixed per Limiter (constructor argument).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "mtrf/rt_controller/limiter/profile.hpp"
#include "mtrf/rt_controller/limiter/result.hpp"

namespace mtrf::rt {

inline constexpr int Dynamic = -1;

namespace limiter_detail {
template <int DoF, class T>
using Vector =
    std::conditional_t<(DoF >= 0), std::array<T, static_cast<std::size_t>(DoF >= 0 ? DoF : 0)>,
                       std::vector<T>>;
}  // namespace limiter_detail

// Per-cycle input. For DoF == Dynamic construct with LimiterInput(dofs) so every vector has the
// size.
template <int DoF>
struct LimiterInput {
  using Vec = limiter_detail::Vector<DoF, double>;
  Vec current_position{};      // rad, setpoint of the previous cycle (feed back new_position)
  Vec current_velocity{};      // rad/s
  Vec current_acceleration{};  // rad/s^2, |.| <= max_acceleration
  Vec target_position{};       // rad, reached at rest (v = a = 0)
  Vec max_velocity{};          // rad/s, > 0
  Vec max_acceleration{};      // rad/s^2, > 0
  Vec max_jerk{};              // rad/s^3, > 0

  LimiterInput() = default;
  explicit LimiterInput(std::size_t dofs) requires(DoF == Dynamic)
      : current_position(dofs),
        current_velocity(dofs),
        current_acceleration(dofs),
        target_position(dofs),
        max_velocity(dofs),
        max_acceleration(dofs),
        max_jerk(dofs) {}
};

// Per-cycle output: the setpoint one control period after the current one.
template <int DoF>
struct LimiterOutput {
  using Vec = limiter_detail::Vector<DoF, double>;
  Vec new_position{};      // rad
  Vec new_velocity{};      // rad/s
  Vec new_acceleration{};  // rad/s^2
  double duration = 0.0;   // s, synchronised duration of the trajectory planned at the last re-plan
  double time = 0.0;       // s, time since that re-plan (= the time of new_position on it)
  double time_remaining = 0.0;   // s, max(duration - time, 0)
  bool new_calculation = false;  // true if this call re-planned

  LimiterOutput() = default;
  explicit LimiterOutput(std::size_t dofs) requires(DoF == Dynamic)
      : new_position(dofs), new_velocity(dofs), new_acceleration(dofs) {}
};

template <int DoF = Dynamic>
class Limiter {
 public:
  using Input = LimiterInput<DoF>;
  using Output = LimiterOutput<DoF>;
  using Result = LimiterResult;

  // delta_time: control period in s (> 0, checked by update_rt()).
  explicit Limiter(double delta_time) requires(DoF >= 0) : delta_time_(delta_time) {}
  Limiter(std::size_t dofs, double delta_time) requires(DoF == Dynamic)
      : delta_time_(delta_time),
        cache_(dofs),
        profiles_(dofs),
        cursors_(dofs),
        last_(dofs),
        fastest_(dofs) {}

  std::size_t dofs() const noexcept { return profiles_.size(); }
  double delta_time() const noexcept { return delta_time_; }

  // Not RT (allocates): changes the joint count of a Dynamic limiter and forgets the trajectory.
  void resize(std::size_t dofs) requires(DoF == Dynamic) {
    cache_.resize(dofs);
    profiles_.resize(dofs);
    cursors_.resize(dofs);
    last_.resize(dofs);
    fastest_.resize(dofs);
    has_plan_ = false;
  }

  // RT: writes where each joint comes to rest when braking time-optimally from the current state
  // (target_position is not used but must be finite). Using these as target_position makes
  // update_rt() a pure brake, each joint stopping as fast as its limits allow and then holding
  // (e.g. for HOLD). Returns an error code, and leaves `positions` untouched, on the same invalid
  // inputs as update_rt().
  Result stopping_positions_rt(const Input& in,
                               limiter_detail::Vector<DoF, double>& positions) const noexcept {
    if constexpr (DoF == Dynamic) {
      if (positions.size() != dofs() || !sizes_match(in)) return Result::ErrorInvalidInput;
    }
    const Result r = validate(in);
    if (r != Result::Working) return r;
    for (std::size_t i = 0; i < dofs(); ++i) {
      positions[i] = in.current_position[i] + joint(in, i).member(0.0).distance;
    }
    return Result::Working;
  }

  // Forgets the cached trajectory: the next update_rt() re-plans.
  void reset() noexcept { has_plan_ = false; }

  // Number of plans that needed the braking fallback since construction (a plan that missed its
  // target numerically; not expected, every property test requires zero). For diagnostics.
  unsigned long fallback_count() const noexcept { return fallbacks_; }

  // RT: advances the setpoint by one period. On an error (negative result) `output` is untouched.
  Result update_rt(const Input& in, Output& out) noexcept {
    if (!(std::isfinite(delta_time_) && delta_time_ > 0.0)) return Result::ErrorInvalidDeltaTime;
    const std::size_t n = dofs();
    if constexpr (DoF == Dynamic) {
      if (!sizes_match(in) || out.new_position.size() != n || out.new_velocity.size() != n ||
          out.new_acceleration.size() != n) {
        return Result::ErrorInvalidInput;
      }
    }
    const bool replan = !has_plan_ || !unchanged(in);
    if (replan) {
      const Result r = validate(in);
      if (r != Result::Working) return r;
      plan(in);
    } else {
      ++step_;
    }
    const double t = static_cast<double>(step_) * delta_time_;
    bool finished = true;
    for (std::size_t i = 0; i < n; ++i) {
      const limiter_detail::Profile& prof = profiles_[i];
      double p, v, a;
      if (t >= prof.duration()) {
        p = prof.target;
        v = 0.0;
        a = 0.0;
      } else {
        const limiter_detail::State s = prof.at(t, cursors_[i]);
        p = s.p;
        v = s.v;
        a = s.a;
        finished = false;
      }
      out.new_position[i] = p;
      out.new_velocity[i] = v;
      out.new_acceleration[i] = a;
      last_[i] = {p, v, a};
    }
    out.duration = duration_;
    out.time = t;
    out.time_remaining = t < duration_ ? duration_ - t : 0.0;
    out.new_calculation = replan;
    if (intermediate_ && finished) {
      has_plan_ = false;  // the brake ended at rest: the next call plans the motion to the target
      return Result::Working;
    }
    return finished ? Result::Finished : Result::Working;
  }

 private:
  bool sizes_match(const Input& in) const noexcept {
    const std::size_t n = dofs();
    return in.current_position.size() == n && in.current_velocity.size() == n &&
           in.current_acceleration.size() == n && in.target_position.size() == n &&
           in.max_velocity.size() == n && in.max_acceleration.size() == n &&
           in.max_jerk.size() == n;
  }

  struct Cached {
    double target = 0.0, V = 0.0, A = 0.0, J = 0.0;
  };

  bool unchanged(const Input& in) const noexcept {
    for (std::size_t i = 0; i < dofs(); ++i) {
      const Cached& c = cache_[i];
      const limiter_detail::State& s = last_[i];
      if (in.target_position[i] != c.target || in.max_velocity[i] != c.V ||
          in.max_acceleration[i] != c.A || in.max_jerk[i] != c.J || in.current_position[i] != s.p ||
          in.current_velocity[i] != s.v || in.current_acceleration[i] != s.a) {
        return false;
      }
    }
    return true;
  }

  Result validate(const Input& in) const noexcept {
    for (std::size_t i = 0; i < dofs(); ++i) {
      if (!std::isfinite(in.current_position[i]) || !std::isfinite(in.current_velocity[i]) ||
          !std::isfinite(in.current_acceleration[i]) || !std::isfinite(in.target_position[i])) {
        return Result::ErrorInvalidInput;
      }
      if (!(std::isfinite(in.max_velocity[i]) && in.max_velocity[i] > 0.0) ||
          !(std::isfinite(in.max_acceleration[i]) && in.max_acceleration[i] > 0.0) ||
          !(std::isfinite(in.max_jerk[i]) && in.max_jerk[i] > 0.0)) {
        return Result::ErrorInvalidLimits;
      }
      if (std::fabs(in.current_acceleration[i]) > in.max_acceleration[i] * (1.0 + 1e-9)) {
        return Result::ErrorStateOutsideLimits;
      }
    }
    return Result::Working;
  }

  limiter_detail::Joint joint(const Input& in, std::size_t i) const noexcept {
    limiter_detail::Joint j;
    j.A = in.max_acceleration[i];
    j.V = in.max_velocity[i];
    j.J = in.max_jerk[i];
    j.inv_A = 1.0 / j.A;
    j.inv_J = 1.0 / j.J;
    j.v0 = in.current_velocity[i];
    // Accepted states may exceed A by 1e-9 relative; the profile math needs |a0| <= A.
    j.a0 = std::fmin(std::fmax(in.current_acceleration[i], -j.A), j.A);
    j.dist = in.target_position[i] - in.current_position[i];
    return j;
  }

  void plan(const Input& in) noexcept {
    const std::size_t n = dofs();
    for (std::size_t i = 0; i < n; ++i) fastest_[i] = limiter_detail::fastest(joint(in, i));
    double T = limiter_detail::synchronized_duration(fastest_, n);
    bool ok = true;
    for (std::size_t i = 0; i < n && ok; ++i) {
      ok = limiter_detail::plan_for_duration(profiles_[i], in.current_position[i],
                                             in.target_position[i], joint(in, i), fastest_[i], T);
    }
    intermediate_ = !ok;
    if (!ok) {
      // Safe fallback (not expected; docs/limiter.md): every joint brakes time-optimally to rest,
      // then the motion to the target is planned from rest.
      T = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        limiter_detail::plan_stop(profiles_[i], in.current_position[i], joint(in, i));
        T = std::fmax(T, profiles_[i].duration());
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      cache_[i] = {in.target_position[i], in.max_velocity[i], in.max_acceleration[i],
                   in.max_jerk[i]};
      cursors_[i] = 0;
    }
    duration_ = T;
    step_ = 1;
    has_plan_ = true;
    if (!ok) ++fallbacks_;
  }

  double delta_time_;
  limiter_detail::Vector<DoF, Cached> cache_{};
  limiter_detail::Vector<DoF, limiter_detail::Profile> profiles_{};
  limiter_detail::Vector<DoF, int> cursors_{};
  limiter_detail::Vector<DoF, limiter_detail::State> last_{};
  limiter_detail::Vector<DoF, limiter_detail::Fastest> fastest_{};
  double duration_ = 0.0;
  long step_ = 0;
  bool has_plan_ = false;
  bool intermediate_ = false;
  unsigned long fallbacks_ = 0;
};

}  // namespace mtrf::rt
