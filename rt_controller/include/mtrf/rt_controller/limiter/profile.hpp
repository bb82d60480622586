// One-joint jerk-limited profile math for mtrf::rt::Limiter (docs/limiter.md).
//
// A profile takes a joint from (p0, v0, a0) to (target, 0, 0) with |v| <= V, |a| <= A, |j| <= J.
// It is the classic seven-phase S-curve (e.g. K. Erkorkmaz and Y. Altintas, "High speed CNC system
// design. Part I: jerk limited trajectory generation", IJMTM 41(9), 2001; T. Kroeger, "On-Line
// Trajectory Generation in Robotic Systems", Springer STAR 58, 2010, ch. 4), written as a family
// parameterised by one number, the signed cruise velocity vp:
//   1. change velocity from (v0, a0) to (vp, 0) as fast as A and J allow (three constant-jerk
//      phases: jerk sigma*J, 0, -sigma*J; the first or second may be empty),
//   2. cruise at vp (a = 0) for t_cruise >= 0,
//   3. change velocity from (vp, 0) to (0, 0) the same way.
// The remaining distance g(vp) = s * (target - p0 - D(vp)), D = distance of parts 1 and 3, must be
// >= 0 so that t_cruise = g / |vp|. The time-optimal member is the largest |vp| <= V with g >= 0;
// a longer duration T (time synchronisation) is reached by lowering |vp| until
//   G(w) = w * (t1(w) + t3(w) - T) + g(w) = 0,   w = |vp|,
// a continuous function with G(0) = g(0) >= 0 and G(w_fastest) <= 0, so a bracketing root search
// always succeeds (this is the "stretch by lowering the velocity peak" idea of Kroeger's type-IV
// OTG and of Berscheid and Kroeger, "Jerk-limited Real-time Trajectory Generation with Arbitrary
// Target States", RSS 2021, restricted to a target at rest). All code here is written from these
// equations; nothing is copied from an implementation.
//
// Everything is noexcept, allocation-free and bounded in iterations.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace mtrf::rt::limiter_detail {

struct State {
  double p = 0.0;  // rad
  double v = 0.0;  // rad/s
  double a = 0.0;  // rad/s^2
};

// Exact integration of a constant-jerk phase of duration t.
inline State integrate(const State& s, double jerk, double t) noexcept {
  return {s.p + t * (s.v + t * (0.5 * s.a + t * jerk * (1.0 / 6.0))),
          s.v + t * (s.a + 0.5 * t * jerk), s.a + t * jerk};
}

// Time-optimal velocity change (v0, a0) -> (vt, 0): jerk `jerk` for t1, 0 for t2, -jerk for t3.
struct VelocityChange {
  double t1 = 0.0, t2 = 0.0, t3 = 0.0;
  double jerk = 0.0;  // signed, +-J
  double duration() const noexcept { return t1 + t2 + t3; }
};

// Precondition: |a0| <= A, A > 0, J > 0. Bringing a0 to zero directly ends at
// v_free = v0 + a0|a0|/(2J); above it the acceleration first rises (sigma = +1), below it falls.
// With peak acceleration ap (sigma-mirrored): dv = (2 ap^2 - a0^2) / (2J) + ap * t2.
// inv_A = 1/A and inv_J = 1/J are passed in: this is the innermost function of every search.
inline VelocityChange velocity_change(double v0, double a0, double vt, double A, double J,
                                      double inv_A, double inv_J) noexcept {
  const double dv = vt - v0;
  const double sigma = (dv >= 0.5 * a0 * std::fabs(a0) * inv_J) ? 1.0 : -1.0;
  const double a0s = sigma * a0;
  const double dvs = sigma * dv;
  double ap = std::sqrt(std::max(J * dvs + 0.5 * a0s * a0s, 0.0));
  ap = std::max(ap, std::max(a0s, 0.0));  // rounding at the branch switch
  VelocityChange c;
  if (ap > A) {
    ap = A;
    c.t2 = std::max((dvs - 0.5 * (2.0 * A * A - a0s * a0s) * inv_J) * inv_A, 0.0);
  }
  c.t1 = std::max((ap - a0s) * inv_J, 0.0);
  c.t3 = ap * inv_J;
  c.jerk = sigma * J;
  return c;
}

// Parts 1 and 3 of the family for one cruise velocity vp.
struct Member {
  VelocityChange change;  // (v0, a0) -> (vp, 0)
  VelocityChange stop;    // (vp, 0) -> (0, 0)
  double distance = 0.0;  // D(vp): displacement of both parts, rad
  double time() const noexcept { return change.duration() + stop.duration(); }
};

struct Joint {
  double v0 = 0.0, a0 = 0.0;
  double dist = 0.0;  // target - p0
  double V = 0.0, A = 0.0, J = 0.0;
  double inv_A = 0.0, inv_J = 0.0;  // 1/A, 1/J

  Member member(double vp) const noexcept {
    Member m;
    m.change = velocity_change(v0, a0, vp, A, J, inv_A, inv_J);
    m.stop = velocity_change(vp, 0.0, 0.0, A, J, inv_A, inv_J);
    State s{0.0, v0, a0};
    s = integrate(s, m.change.jerk, m.change.t1);
    s = integrate(s, 0.0, m.change.t2);
    s = integrate(s, -m.change.jerk, m.change.t3);
    // The stop from (vp, 0) has a velocity point-symmetric about its midpoint: mean vp / 2.
    m.distance = s.p + 0.5 * vp * m.stop.duration();
    return m;
  }
};

// Bracketing root search (Illinois variant of regula falsi, with a bisection step whenever the
// bracket fails to halve in two iterations). Precondition: f(lo) and f(hi) have opposite signs or
// one is zero. Returns x with |f(x)| <= ftol, or, if the bracket shrinks to rounding level first
// (f steeper than double resolution near the root), the bracket end with f >= 0. At most 100
// evaluations.
template <class F>
double find_root(F&& f, double lo, double flo, double hi, double fhi, double ftol) noexcept {
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  int side = 0;
  double width_before = std::fabs(hi - lo) * 2.0;
  for (int it = 0; it < 100; ++it) {
    const double width = std::fabs(hi - lo);
    double x;
    if (it % 2 == 0 && width > 0.5 * width_before) {
      x = 0.5 * (lo + hi);
    } else {
      x = (lo * fhi - hi * flo) / (fhi - flo);
      if (!(x > std::min(lo, hi) && x < std::max(lo, hi))) x = 0.5 * (lo + hi);
    }
    if (it % 2 == 0) width_before = width;
    if (width <= 1e-15 * std::max(std::fabs(lo), std::fabs(hi))) break;
    const double fx = f(x);
    if (std::fabs(fx) <= ftol) return x;
    if ((fx > 0.0) == (fhi > 0.0)) {
      hi = x;
      fhi = fx;
      if (side == -1) flo *= 0.5;
      side = -1;
    } else {
      lo = x;
      flo = fx;
      if (side == +1) fhi *= 0.5;
      side = +1;
    }
  }
  return flo >= 0.0 ? lo : hi;
}

// Step 1 of a plan: the durations one joint can reach, as at most two intervals of w = |vp|.
//
// The direction s is where the target lies as seen from the time-optimal stopping point (if the
// stop overshoots the target the profile reverses). A duration T is reached on a w-interval [lo,
// hi] with g >= 0 throughout whenever G(lo) and G(hi) differ in sign (G = w * (T(w) - T),
// intermediate value theorem); only the interval ends are evaluated, so nothing assumes T(w) is
// monotone.
//   Interval A = [0, w_a]: G(0) = g(0) > 0, so every T >= t_a = T(w_a) is reachable.
//   Interval B = [w_b_lo, w_b_hi] exists only when the joint moves towards the target and its
//   stopping point lies just short of it: then g dips below zero for intermediate w (slowing to w
//   and braking a second time needs more distance than one stop) and splits the family. B holds
//   the faster members; it reaches the T between its two end times, and the durations between B
//   and t_a are blocked for this joint (cf. the "blocked intervals" of Berscheid and Kroeger 2021).
struct Fastest {
  double s = 1.0;       // direction of the cruise velocity
  double g_zero = 0.0;  // g(0) >= 0, rad
  double d_stop = 0.0;  // D(0): displacement of the time-optimal stop, rad
  double w_a = 0.0;     // end of interval A, rad/s
  double t_a = 0.0;     // duration at w_a, s
  bool has_b = false;
  double w_b_lo = 0.0, w_b_hi = 0.0;  // rad/s
  double t_b_lo = 0.0, t_b_hi = 0.0;  // durations at w_b_lo, w_b_hi, s

  double t_fast() const noexcept { return has_b ? std::min(t_a, std::min(t_b_lo, t_b_hi)) : t_a; }
  bool b_reaches(double T) const noexcept {
    return has_b && T >= std::min(t_b_lo, t_b_hi) && T <= std::max(t_b_lo, t_b_hi);
  }
  bool reaches(double T) const noexcept { return T >= t_a || b_reaches(T); }
};

inline double distance_tolerance(const Joint& j, double d_stop) noexcept {
  return 1e-13 * (std::fabs(j.dist) + std::fabs(d_stop)) + 1e-15;
}

// Duration of the member at an interval end w: parts 1 and 3 plus the cruise over whatever g >= 0
// remains (the full cruise at V, or a root residual), so that the member ends on the target.
inline double end_time(const Joint& j, double s, double w) noexcept {
  const Member m = j.member(s * w);
  const double g = s * (j.dist - m.distance);
  return m.time() + (w > 0.0 && g > 0.0 ? g / w : 0.0);
}

// Fastest member on [lo, V] where g decreases (accelerating branch) and g(lo) >= 0: cruise at V
// if g(V) >= 0, else the root of g. Returns w and sets its duration t.
template <class Gf>
double accelerating_end(const Joint& j, double s, Gf&& g, double lo, double g_lo, double ftol,
                        double& t) noexcept {
  const Member mv = j.member(s * j.V);
  const double g_v = s * (j.dist - mv.distance);
  if (g_v >= 0.0) {
    t = mv.time() + g_v / j.V;
    return j.V;
  }
  const double w = find_root(g, lo, g_lo, j.V, g_v, ftol);
  t = end_time(j, s, w);
  return w;
}

inline Fastest fastest(const Joint& j) noexcept {
  Fastest out;
  const Member stop = j.member(0.0);
  out.d_stop = stop.distance;
  const double r = j.dist - stop.distance;
  const double ftol = distance_tolerance(j, stop.distance);
  if (std::fabs(r) <= ftol) {  // the stopping point is the target: stop, then hold
    out.t_a = stop.time();
    return out;
  }
  out.s = r > 0.0 ? 1.0 : -1.0;
  out.g_zero = std::fabs(r);
  const double s = out.s;
  auto g = [&](double w) noexcept { return s * (j.dist - j.member(s * w).distance); };

  const double v_free_s = s * (j.v0 + 0.5 * j.a0 * std::fabs(j.a0) * j.inv_J);
  if (!(v_free_s > 0.0)) {
    out.w_a = accelerating_end(j, s, g, 0.0, out.g_zero, ftol, out.t_a);
    return out;
  }
  // Decelerating branch w in [0, wb] (g unimodal there): look for a point with g < 0. All
  // velocities of these members lie in [0, vm] and their durations are at most
  // t_change(0) + t_stop(wb), which bounds D and usually makes the search unnecessary.
  const double wb = std::min(v_free_s, j.V);
  const Member mb = j.member(s * wb);
  const double vm = std::max(s * j.v0, v_free_s);
  const double bound = vm * (stop.time() + mb.stop.duration());
  const double g_b = s * (j.dist - mb.distance);
  double w_neg = -1.0, g_neg = 0.0;
  if (g_b < 0.0) {
    w_neg = wb;
    g_neg = g_b;
  } else if (s * j.dist < bound) {
    constexpr double kR = 0.6180339887498949;  // golden-section search for the minimum of g
    double lo = 0.0, hi = wb;
    double x1 = hi - kR * (hi - lo), x2 = lo + kR * (hi - lo);
    double f1 = g(x1), f2 = g(x2);
    for (int it = 0; it < 48 && f1 >= 0.0 && f2 >= 0.0; ++it) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - kR * (hi - lo);
        f1 = g(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + kR * (hi - lo);
        f2 = g(x2);
      }
    }
    if (f1 < 0.0) {
      w_neg = x1;
      g_neg = f1;
    } else if (f2 < 0.0) {
      w_neg = x2;
      g_neg = f2;
    }
  }
  if (w_neg < 0.0) {  // g >= 0 on the whole decelerating branch: one interval
    out.w_a = accelerating_end(j, s, g, wb, g_b, ftol, out.t_a);
    return out;
  }
  out.w_a = find_root(g, 0.0, out.g_zero, w_neg, g_neg, ftol);
  out.t_a = end_time(j, s, out.w_a);
  if (g_b >= 0.0) {  // the faster interval B = [upcrossing of g, accelerating end]
    out.w_b_lo = find_root(g, w_neg, g_neg, wb, g_b, ftol);
    out.t_b_lo = end_time(j, s, out.w_b_lo);
    out.w_b_hi = accelerating_end(j, s, g, wb, g_b, ftol, out.t_b_hi);
    out.has_b = std::min(out.t_b_lo, out.t_b_hi) < out.t_a;
  }
  return out;
}

// The synchronised duration: the smallest T >= every joint's fastest duration that every joint
// can reach (raising T past a joint's blocked interval at most once per joint).
template <class Range>
double synchronized_duration(const Range& joints, std::size_t n) noexcept {
  double T = 0.0;
  for (std::size_t i = 0; i < n; ++i) T = std::max(T, joints[i].t_fast());
  for (std::size_t pass = 0; pass <= n; ++pass) {
    bool raised = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!joints[i].reaches(T)) {
        T = joints[i].t_a;
        raised = true;
      }
    }
    if (!raised) break;
  }
  return T;
}

// A planned joint trajectory: up to seven constant-jerk segments, then hold at `target`.
struct Profile {
  static constexpr int kMaxSegments = 7;
  std::array<double, kMaxSegments + 1> t_start{};  // t_start[n] = duration
  std::array<double, kMaxSegments> p{}, v{}, a{}, jerk{};
  int n = 0;
  double target = 0.0;

  double duration() const noexcept { return t_start[static_cast<std::size_t>(n)]; }

  // State at time t in [0, duration()); `cursor` must not decrease between calls on one profile.
  State at(double t, int& cursor) const noexcept {
    while (cursor + 1 < n && t >= t_start[static_cast<std::size_t>(cursor) + 1]) ++cursor;
    const auto k = static_cast<std::size_t>(cursor);
    return integrate({p[k], v[k], a[k]}, jerk[k], t - t_start[k]);
  }

  // End state of the last segment (before snapping to the target).
  State end() const noexcept {
    if (n == 0) return {p[0], v[0], a[0]};
    const auto k = static_cast<std::size_t>(n - 1);
    return integrate({p[k], v[k], a[k]}, jerk[k], t_start[k + 1] - t_start[k]);
  }
};

// Builds the profile: change to vp, cruise for t_cruise, stop. Zero-length segments are dropped.
inline void build(Profile& prof, double p0, const Joint& j, const Member& m, double t_cruise,
                  double target) noexcept {
  const double dur[7] = {m.change.t1, m.change.t2, m.change.t3, t_cruise,
                         m.stop.t1,   m.stop.t2,   m.stop.t3};
  const double jk[7] = {m.change.jerk, 0.0, -m.change.jerk, 0.0, m.stop.jerk, 0.0, -m.stop.jerk};
  State s{p0, j.v0, j.a0};
  double t = 0.0;
  int n = 0;
  for (int i = 0; i < 7; ++i) {
    if (!(dur[i] > 0.0)) continue;
    const auto k = static_cast<std::size_t>(n);
    prof.t_start[k] = t;
    prof.p[k] = s.p;
    prof.v[k] = s.v;
    prof.a[k] = s.a;
    prof.jerk[k] = jk[i];
    s = integrate(s, jk[i], dur[i]);
    t += dur[i];
    ++n;
  }
  if (n == 0) {
    prof.p[0] = s.p;
    prof.v[0] = s.v;
    prof.a[0] = s.a;
    prof.jerk[0] = 0.0;
    prof.t_start[0] = 0.0;
  }
  prof.n = n;
  prof.t_start[static_cast<std::size_t>(n)] = t;
  prof.target = target;
}

// Step 2: the member that lasts exactly T (a duration f.reaches()). Returns false when the result
// does not meet the target (not expected; the caller then brakes to rest instead).
inline bool plan_for_duration(Profile& prof, double p0, double target, const Joint& j,
                              const Fastest& f, double T) noexcept {
  const double s = f.s;
  const double ftol = distance_tolerance(j, f.d_stop);
  auto G = [&](double x) noexcept {
    const Member m = j.member(s * x);
    return x * (m.time() - T) + s * (j.dist - m.distance);
  };
  // The interval end nearer in duration is used as is when T is within rounding of its time.
  // G(end) = w_end * (t_end - T) holds by the definition of t_end (end_time()).
  double w_end, t_end, w_other, g_other;
  if (T < f.t_a && f.b_reaches(T)) {
    const bool hi_faster = f.t_b_hi <= f.t_b_lo;
    w_end = hi_faster ? f.w_b_hi : f.w_b_lo;
    t_end = hi_faster ? f.t_b_hi : f.t_b_lo;
    w_other = hi_faster ? f.w_b_lo : f.w_b_hi;
    g_other = w_other * ((hi_faster ? f.t_b_lo : f.t_b_hi) - T);
  } else {
    w_end = f.w_a;
    t_end = f.t_a;
    w_other = 0.0;
    g_other = f.g_zero;
  }
  double w = w_end;
  if (T > t_end && w_other != w_end) {
    const double g_end = w_end * (t_end - T);
    if ((g_end >= 0.0) != (g_other >= 0.0)) w = find_root(G, w_other, g_other, w_end, g_end, ftol);
  }
  const Member m = j.member(s * w);
  const double g = s * (j.dist - m.distance);
  // Accepted end error: 1e-9 of the distance, with a 1 nrad floor for extreme stretches (e.g. a
  // 3 ms move stretched to 400 s with J ~ 1e6 rad/s^3 accumulates ~3e-10 rad of rounding). The
  // end snap moves the setpoint by at most this while v ~ 0: harmless for every limit.
  const double ptol = 1e-9 * (std::fabs(j.dist) + std::fabs(f.d_stop)) + 1e-9;
  double t_cruise = std::max(T - m.time(), 0.0);
  if (w > 0.0 && std::fabs(g - w * t_cruise) > ptol) {
    // Only at an interval end, or where T(w) is steeper than double resolution (a root search
    // that stalled): cruise over exactly the remaining distance; the duration then differs
    // from T by the (sub-microsecond) step of T(w) at that point.
    if (g < 0.0) return false;
    t_cruise = g / w;
  }
  // w = 0: the joint stops on its target and holds there; the hold needs no segment (after its
  // profile a joint outputs the target exactly).
  if (w == 0.0) t_cruise = 0.0;
  build(prof, p0, j, m, t_cruise, target);
  const State e = prof.end();
  return std::fabs(e.p - target) <= ptol && std::fabs(e.v) <= 1e-9 * j.V &&
         std::fabs(e.a) <= 1e-9 * j.A;
}

// Fallback: time-optimal stop from (p0, v0, a0), then hold where it stops.
inline void plan_stop(Profile& prof, double p0, const Joint& j) noexcept {
  const Member m = j.member(0.0);
  build(prof, p0, j, m, 0.0, p0 + m.distance);
  prof.target = prof.end().p;
}

}  // namespace mtrf::rt::limiter_detail
