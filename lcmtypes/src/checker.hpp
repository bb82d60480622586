#pragma once
// Internal helper for the validators: records the first failed rule as
// "<type>.<field>[<i>] = <value>: <rule>" and ignores every check after it.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "mtrf/msg/verdict.hpp"

namespace mtrf::msg::detail {

class Checker {
 public:
  explicit Checker(const char* type_name) : type_(type_name) {}

  bool failed() const { return !reason_.empty(); }
  Verdict verdict() const { return failed() ? Verdict::reject(reason_) : Verdict(); }

  void fail(std::string_view field, std::string_view value, std::string_view rule) {
    if (failed()) return;
    // Built with append(): GCC 12 reports a false -Wrestrict on chains of operator+ (PR 105329).
    reason_.append(type_).append(".").append(field).append(" = ").append(value).append(": ").append(
        rule);
  }

  void finite(const char* field, double v) {
    if (!std::isfinite(v)) fail(field, str(v), "must be finite");
  }
  template <class Seq>
  void finite_each(const char* field, const Seq& values) {
    for (std::size_t i = 0; i < std::size(values) && !failed(); ++i) {
      if (!std::isfinite(static_cast<double>(values[i]))) {
        fail(indexed(field, i), str(static_cast<double>(values[i])), "must be finite");
      }
    }
  }
  // Sizes: the array's length must equal `expected`; `what` says where expected comes from.
  void size_equals(const char* field, int64_t got, int64_t expected, const char* what) {
    if (got != expected) {
      fail(field, std::to_string(got),
           "must equal " + std::to_string(expected) + " (" + what + ")");
    }
  }
  void vector_size(const char* field, std::size_t got, int64_t count, const char* count_field) {
    if (static_cast<int64_t>(got) != count) {
      fail(field, "array of " + std::to_string(got),
           std::string("length must equal ") + count_field + " = " + std::to_string(count));
    }
  }
  void at_least(const char* field, int64_t v, int64_t min) {
    if (v < min) fail(field, std::to_string(v), "must be >= " + std::to_string(min));
  }
  void at_least(const char* field, double v, double min) {
    if (!(v >= min)) fail(field, str(v), "must be >= " + str(min));
  }
  void in_range(const char* field, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) fail(field, str(v), "must be in [" + str(lo) + ", " + str(hi) + "]");
  }
  void one_of(const char* field, int64_t v, std::initializer_list<int64_t> allowed,
              const char* what) {
    for (int64_t a : allowed) {
      if (a == v) return;
    }
    fail(field, std::to_string(v), std::string("unknown ") + what);
  }
  void boolean(const char* field, int8_t v) {
    if (v != 0 && v != 1) fail(field, std::to_string(v), "must be 0 or 1");
  }
  // A (w, x, y, z) quaternion must be finite and of unit norm within `tolerance`.
  void unit_quaternion(const char* field, const double (&q)[4], double tolerance = 1e-3) {
    finite_each(field, q);
    if (failed()) return;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > tolerance) {
      fail(field, "norm " + str(norm),
           "must be a unit quaternion (|norm - 1| <= " + str(tolerance) + ")");
    }
  }

  static std::string str(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", v);
    return buf;
  }
  static std::string indexed(std::string_view field, std::size_t i) {
    std::string s(field);
    s.append("[").append(std::to_string(i)).append("]");
    return s;
  }

 private:
  std::string type_;
  std::string reason_;
};

}  // namespace mtrf::msg::detail
