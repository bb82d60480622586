#include "mtrf/rt_controller/kinematic_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include <Eigen/Dense>

namespace mtrf::rt {
namespace {

// Joints that a joint equality ties to another (a mirror finger, a slide moved by a motor's
// pulley) are placed where the equality puts them: MuJoCo's polynomial
// q1 - q1_ref = sum_k c_k (q2 - q2_ref)^k. mj_kinematics ignores equalities, and without this
// the end-effector site of a robot whose motors drive slides would not move. RT-safe.
void place_coupled_joints(const mjModel& m, mjData& d) noexcept {
  for (int e = 0; e < m.neq; ++e) {
    if (m.eq_type[e] != mjEQ_JOINT || m.eq_active[e] == 0 || m.eq_obj2id[e] < 0) continue;
    const int q1 = m.jnt_qposadr[m.eq_obj1id[e]], q2 = m.jnt_qposadr[m.eq_obj2id[e]];
    const mjtNum* c = m.eq_data + static_cast<std::ptrdiff_t>(e) * mjNEQDATA;
    const double x = d.qpos[q2] - m.qpos0[q2];
    d.qpos[q1] = m.qpos0[q1] + c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])));
  }
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = [](const char* message) {
      throw std::runtime_error(std::string("MuJoCo error: ") + message);
    };
    mju_user_warning = [](const char* message) {
      std::fprintf(stderr, "MuJoCo warning: %s\n", message);
    };
  });
}

MjcfModel::MjcfModel(const std::string& mjcf_path, const robot::Description& d) {
  install_mujoco_handlers();
  char error[1024] = "";
  model_ = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
  if (model_ == nullptr) throw std::runtime_error(mjcf_path + ": cannot load MJCF: " + error);
  for (const robot::Joint& j : d.joints) {
    const int id = mj_name2id(model_, mjOBJ_JOINT, j.name.c_str());
    if (id < 0 || model_->jnt_type[id] != mjJNT_HINGE) {
      mj_deleteModel(model_);
      throw std::runtime_error(mjcf_path + ": no hinge joint '" + j.name + "' (robot " +
                               d.source_path + ")");
    }
    qpos_adr_.push_back(model_->jnt_qposadr[id]);
    dof_adr_.push_back(model_->jnt_dofadr[id]);
  }
  ee_site_ = mj_name2id(model_, mjOBJ_SITE, d.ee_site.c_str());
  if (ee_site_ < 0) {
    mj_deleteModel(model_);
    throw std::runtime_error(mjcf_path + ": no site '" + d.ee_site + "' (ee_site of " +
                             d.source_path + ")");
  }
}

MjcfModel::~MjcfModel() {
  mj_deleteModel(model_);
}

Kinematics::Kinematics(const MjcfModel& model, const robot::Description& d, IkSettings settings)
    : model_(&model),
      data_(mj_makeData(model.model())),
      settings_(settings),
      jacp_(static_cast<std::size_t>(3 * model.model()->nv)),
      jacr_(static_cast<std::size_t>(3 * model.model()->nv)) {
  for (int j : d.arm_joints()) {
    arm_.push_back(j);
    const auto& l = d.joints[static_cast<std::size_t>(j)].limits;
    lo_.push_back(l.position_min_rad + l.soft_margin_rad);
    hi_.push_back(l.position_max_rad - l.soft_margin_rad);
  }
}

Kinematics::~Kinematics() {
  mj_deleteData(data_);
}

void Kinematics::set_q(const double* q_rad) {
  for (std::size_t j = 0; j < model_->n_joints(); ++j) data_->qpos[model_->qpos_adr(j)] = q_rad[j];
  place_coupled_joints(*model_->model(), *data_);
  mj_kinematics(model_->model(), data_);
  mj_comPos(model_->model(), data_);
}

Pose Kinematics::ee_pose(const double* q_rad) {
  set_q(q_rad);
  Pose p;
  const int s = model_->ee_site();
  for (int i = 0; i < 3; ++i) p.pos_m[static_cast<std::size_t>(i)] = data_->site_xpos[3 * s + i];
  mju_mat2Quat(p.quat_wxyz.data(), data_->site_xmat + 9 * s);
  return p;
}

IkResult Kinematics::solve(const Pose& target, double* q_rad) {
  const mjModel* m = model_->model();
  const int s = model_->ee_site();
  const auto n_arm = static_cast<Eigen::Index>(arm_.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n_arm);
  IkResult r;
  for (r.iterations = 0; r.iterations <= settings_.max_iterations; ++r.iterations) {
    set_q(q_rad);
    // Error: position p* - p and rotation vector of q* q^-1, both in the world frame.
    Eigen::Matrix<double, 6, 1> e;
    for (int i = 0; i < 3; ++i)
      e(i) = target.pos_m[static_cast<std::size_t>(i)] - data_->site_xpos[3 * s + i];
    mjtNum quat[4], inverse[4], delta[4], rotvec[3];
    mju_mat2Quat(quat, data_->site_xmat + 9 * s);
    mju_negQuat(inverse, quat);
    mju_mulQuat(delta, target.quat_wxyz.data(), inverse);
    if (delta[0] < 0)
      for (double& c : delta) c = -c;  // the short way round
    mju_quat2Vel(rotvec, delta, 1.0);
    for (int i = 0; i < 3; ++i) e(3 + i) = rotvec[i];
    r.position_error_m = e.head<3>().norm();
    r.orientation_error_rad = e.tail<3>().norm();
    if (r.position_error_m <= settings_.position_tolerance_m &&
        r.orientation_error_rad <= settings_.orientation_tolerance_rad) {
      r.converged = true;
      break;
    }
    if (r.iterations == settings_.max_iterations) break;
    mj_jacSite(m, data_, jacp_.data(), jacr_.data(), s);
    for (Eigen::Index c = 0; c < n_arm; ++c) {
      const int dof = model_->dof_adr(static_cast<std::size_t>(arm_[static_cast<std::size_t>(c)]));
      for (int i = 0; i < 3; ++i) {
        const std::size_t at = static_cast<std::size_t>(i) * static_cast<std::size_t>(m->nv) +
                               static_cast<std::size_t>(dof);
        J(i, c) = jacp_[at];
        J(3 + i, c) = jacr_[at];
      }
    }
    // Damped least squares on the weighted rows: dq = J^T (J J^T + lambda^2 I)^-1 e. A joint on
    // its bound that the step would push further out is locked (its column zeroed) and the step
    // solved again, so that the other joints serve the pose as well as they can instead of
    // moving for a share the clamp would then discard.
    J.bottomRows<3>() *= settings_.orientation_weight_m_per_rad;
    e.tail<3>() *= settings_.orientation_weight_m_per_rad;
    const double l2 = settings_.damping * settings_.damping;
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(n_arm);
    for (Eigen::Index pass = 0; pass <= n_arm; ++pass) {
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + l2 * Eigen::Matrix<double, 6, 6>::Identity();
      dq = J.transpose() * A.ldlt().solve(e);
      bool locked = false;
      for (Eigen::Index c = 0; c < n_arm; ++c) {
        const auto k = static_cast<std::size_t>(c);
        const double q = q_rad[arm_[k]];
        if ((q <= lo_[k] && dq(c) < 0) || (q >= hi_[k] && dq(c) > 0)) {
          J.col(c).setZero();
          dq(c) = 0;
          locked = true;
        }
      }
      if (!locked) break;
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    const double scale = largest > settings_.max_step_rad ? settings_.max_step_rad / largest : 1.0;
    for (Eigen::Index c = 0; c < n_arm; ++c) {
      const auto k = static_cast<std::size_t>(c);
      double& q = q_rad[arm_[k]];
      q = std::clamp(q + scale * dq(c), lo_[k], hi_[k]);
    }
  }
  return r;
}

MujocoGravity::MujocoGravity(const MjcfModel& model)
    : model_(&model),
      data_(mj_makeData(model.model())),
      bias_(static_cast<std::size_t>(model.model()->nv)),
      jacp_(3 * static_cast<std::size_t>(model.model()->nv)) {
  for (int i = 0; i < model.model()->nv; ++i) data_->qvel[i] = 0;
}

MujocoGravity::~MujocoGravity() {
  mj_deleteData(data_);
}

void MujocoGravity::gravity_rt(const double* q_rad, double* tau_Nm) noexcept {
  const mjModel* m = model_->model();
  for (std::size_t j = 0; j < model_->n_joints(); ++j) data_->qpos[model_->qpos_adr(j)] = q_rad[j];
  place_coupled_joints(*m, *data_);
  mj_kinematics(m, data_);
  mj_comPos(m, data_);
  // qvel = 0, qacc = 0 (flg_acc = 0): the bias force is gravity alone.
  mj_rne(m, data_, 0, bias_.data());
  for (std::size_t j = 0; j < model_->n_joints(); ++j)
    tau_Nm[j] = bias_[static_cast<std::size_t>(model_->dof_adr(j))];
}

}  // namespace mtrf::rt

namespace mtrf::rt {

bool MujocoGravity::ee_position_rt(double* p_m) const noexcept {
  const int s = model_->ee_site();
  for (int i = 0; i < 3; ++i) p_m[i] = data_->site_xpos[3 * s + i];
  return true;
}

bool MujocoGravity::ee_jacobian_rt(double* jacobian_m_per_rad) noexcept {
  // gravity_rt ran mj_kinematics and mj_comPos at this q: all that mj_jacSite reads.
  const int nv = model_->model()->nv;
  mj_jacSite(model_->model(), data_, jacp_.data(), nullptr, model_->ee_site());
  const std::size_t n = model_->n_joints();
  for (std::size_t j = 0; j < n; ++j) {
    const auto dof = static_cast<std::size_t>(model_->dof_adr(j));
    for (std::size_t i = 0; i < 3; ++i)
      jacobian_m_per_rad[i * n + j] = jacp_[i * static_cast<std::size_t>(nv) + dof];
  }
  return true;
}

}  // namespace mtrf::rt
