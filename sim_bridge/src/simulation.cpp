#include "mtrf/sim_bridge/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace mtrf::sim {
namespace {
std::atomic<int64_t> g_warnings{0};
}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = [](const char* message) {
      throw std::runtime_error(std::string("MuJoCo error: ") + message);
    };
    mju_user_warning = [](const char* message) {
      g_warnings.fetch_add(1);
      std::fprintf(stderr, "MuJoCo warning: %s\n", message);
    };
  });
}

int64_t mujoco_warning_count() {
  return g_warnings.load();
}

Simulation::Simulation(const std::string& scene_path, const robot::Description& d) {
  install_mujoco_handlers();
  char error[1024] = "";
  model_ = mj_loadXML(scene_path.c_str(), nullptr, error, sizeof(error));
  if (model_ == nullptr) throw std::runtime_error(scene_path + ": cannot load MJCF: " + error);
  data_ = mj_makeData(model_);
  for (const robot::Joint& j : d.joints) {
    const int jid = mj_name2id(model_, mjOBJ_JOINT, j.name.c_str());
    const int aid = mj_name2id(model_, mjOBJ_ACTUATOR, j.name.c_str());
    if (jid < 0 || aid < 0 || model_->actuator_trnid[2 * aid] != jid) {
      mj_deleteData(data_);
      mj_deleteModel(model_);
      throw std::runtime_error(scene_path + ": needs a joint and a motor actuator named '" +
                               j.name + "' driving it (robot " + d.source_path + ")");
    }
    qpos_adr_.push_back(model_->jnt_qposadr[jid]);
    dof_adr_.push_back(model_->jnt_dofadr[jid]);
    frictionloss_Nm_.push_back(model_->dof_frictionloss[model_->jnt_dofadr[jid]]);
    actuator_.push_back(aid);
    home_.push_back(j.home_rad);
  }
  q_.resize(d.joints.size());
  qd_.resize(d.joints.size());
  tau_.assign(d.joints.size(), 0.0);
  set_home();
}

Simulation::~Simulation() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void Simulation::set_home() {
  mj_resetData(model_, data_);
  for (std::size_t j = 0; j < home_.size(); ++j) data_->qpos[qpos_adr_[j]] = home_[j];
  satisfy_joint_equalities(*model_, *data_);
  mj_forward(model_, data_);
  read_joints();
}

void satisfy_joint_equalities(const mjModel& m, mjData& d) {
  for (int e = 0; e < m.neq; ++e) {
    if (m.eq_type[e] != mjEQ_JOINT || m.eq_active[e] == 0 || m.eq_obj2id[e] < 0) continue;
    const int q1 = m.jnt_qposadr[m.eq_obj1id[e]], q2 = m.jnt_qposadr[m.eq_obj2id[e]];
    const mjtNum* c = m.eq_data + static_cast<std::ptrdiff_t>(e) * mjNEQDATA;
    const double x = d.qpos[q2] - m.qpos0[q2];
    d.qpos[q1] = m.qpos0[q1] + c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])));
  }
}

void Simulation::read_joints() {
  for (std::size_t j = 0; j < q_.size(); ++j) {
    q_[j] = data_->qpos[qpos_adr_[j]];
    qd_[j] = data_->qvel[dof_adr_[j]];
  }
}

void Simulation::step(VirtualFirmware& firmware, double period_s) {
  const int substeps = std::max(1, static_cast<int>(std::lround(period_s / model_->opt.timestep)));
  for (int k = 0; k < substeps; ++k) {
    read_joints();
    firmware.torques_rt(q_.data(), qd_.data(), data_->time, tau_.data());
    for (std::size_t j = 0; j < tau_.size(); ++j) {
      data_->ctrl[actuator_[j]] = tau_[j];
      // A holding brake is dry friction up to its rating: MuJoCo's frictionloss constraint holds
      // the joint against any load below it, and brakes a moving joint at that torque. Its
      // default softness lets a loaded joint creep (centiradians per second); a stiff reference
      // (2 physics steps) and impedance near 1 make the creep negligible.
      const double brake_Nm = firmware.brake_Nm(static_cast<int>(j));
      const int dof = dof_adr_[j];
      model_->dof_frictionloss[dof] = std::max(frictionloss_Nm_[j], brake_Nm);
      if (brake_Nm > 0) {
        model_->dof_solref[2 * dof] = 0.002;
        model_->dof_solimp[5 * dof] = 0.9999;
        model_->dof_solimp[5 * dof + 1] = 0.9999;
      }
    }
    mj_step(model_, data_);
  }
  read_joints();
  firmware.heat_rt(tau_.data(), period_s);
}

void Simulation::hold(VirtualFirmware& firmware, double period_s) {
  read_joints();
  firmware.torques_rt(q_.data(), qd_.data(), data_->time, tau_.data());
  firmware.heat_rt(tau_.data(), period_s);
}

bool Simulation::body_pose(const std::string& body, BodyPose& out) const {
  const int id = mj_name2id(model_, mjOBJ_BODY, body.c_str());
  if (id < 0) return false;
  for (int i = 0; i < 3; ++i) out.pos_m[static_cast<std::size_t>(i)] = data_->xpos[3 * id + i];
  for (int i = 0; i < 4; ++i) out.quat_wxyz[static_cast<std::size_t>(i)] = data_->xquat[4 * id + i];
  return true;
}

bool Simulation::has_nan() const {
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) return true;
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) return true;
  }
  return false;
}

}  // namespace mtrf::sim
