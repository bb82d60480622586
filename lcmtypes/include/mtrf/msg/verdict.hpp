#pragma once
// Result of validating a received message: empty reason means valid.

#include <string>
#include <utility>

namespace mtrf::msg {

class [[nodiscard]] Verdict {
 public:
  Verdict() = default;
  static Verdict reject(std::string reason) { return Verdict(std::move(reason)); }

  bool ok() const { return reason_.empty(); }
  explicit operator bool() const { return ok(); }
  // Human-readable, names the type, the field, the value and the rule, e.g.
  // "action_t.hand_q_target[3] = nan: must be finite". Empty when ok().
  const std::string& reason() const { return reason_; }

 private:
  explicit Verdict(std::string reason) : reason_(std::move(reason)) {}
  std::string reason_;
};

}  // namespace mtrf::msg
