#pragma once
// Gravity feed-forward for the joint PD (docs/design.md §6): tau_g(q) such that holding still needs
// no position error. The RT thread calls it every cycle: implementations must not allocate.

namespace mtrf::rt {

class GravityModel {
 public:
  virtual ~GravityModel() = default;
  // q_rad and tau_Nm span every joint of the robot description (description order).
  virtual void gravity_rt(const double* q_rad, double* tau_Nm) noexcept = 0;
  // The end-effector position [m, world] at the q of the last gravity_rt() call, when the model
  // knows it (the workspace check uses it); false otherwise.
  virtual bool ee_position_rt(double* /*p_m*/) const noexcept { return false; }
  // The end effector's position Jacobian [m/rad, world] at the same q: 3 rows of one column per
  // joint (description order), row-major, when the model knows it (RECOVERING's move into the
  // box uses it); false otherwise.
  virtual bool ee_jacobian_rt(double* /*jacobian_m_per_rad*/) noexcept { return false; }
};

// No feed-forward (a robot whose joints carry no gravity load, or tests).
class NoGravity final : public GravityModel {
 public:
  explicit NoGravity(int n_joints) : n_(n_joints) {}
  void gravity_rt(const double* /*q_rad*/, double* tau_Nm) noexcept override {
    for (int j = 0; j < n_; ++j) tau_Nm[j] = 0.0;
  }

 private:
  int n_;
};

}  // namespace mtrf::rt
