// Specifies models/ (issue 5, "Models"; names and numbers in docs/models.md): every MuJoCo 2.2.2
// model loads without a message or warning, the robot models agree with the robot YAML files
// (joint names, ranges, one torque motor per joint with ctrlrange = +-torque_Nm), the end
// effector's home position is inside the YAML workspace box, and every scene survives 10 s of
// passive physics at the 1 ms step (docs/design.md §4) without warnings or NaN with the object kept
// inside the arena, whether the robot is held by gravity compensation or collapses limp (the
// motor watchdog's zero-torque state, docs/design.md §6).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sim_bridge/simulation.hpp"
#include "mujoco_test_support.hpp"

namespace {

using mtrf::robot::Description;
using mtrf::test::DataPtr;
using mtrf::test::ModelPtr;

constexpr double kRangeTolerance_rad = 1e-9;
constexpr double kTorqueTolerance_Nm = 1e-9;
constexpr double kTimestep_s = 0.001;         // docs/design.md §4: 1 ms physics step
constexpr double kPassiveDuration_s = 10.0;   // issue 5: 10 s of passive physics
constexpr double kHoldDrift_m = 0.005;        // gravity-compensated end effector may drift this far
constexpr double kObjectRestDrift_m = 0.01;   // an object at rest on the table may creep this far
constexpr double kPenetration_m = 0.001;      // deepest contact allowed at the start
constexpr double kLimitOvershoot_rad = 0.05;  // soft joint-limit constraints give a little

std::string source_path(const std::string& relative) {
  return std::string(MTRF_SOURCE_DIR) + "/" + relative;
}

Description load_yaml(const std::string& relative) {
  return mtrf::robot::load_description(source_path(relative));
}

int joint_id(const mjModel& m, const std::string& name) {
  return mj_name2id(&m, mjOBJ_JOINT, name.c_str());
}

// The fixed body the robot hangs from: parent of the body of the first YAML joint.
int robot_root_body(const mjModel& m, const Description& desc) {
  const int j = joint_id(m, desc.joints.front().name);
  return j < 0 ? -1 : m.body_parentid[m.jnt_bodyid[j]];
}

// Checks what the controller relies on: YAML joint i is a limited hinge with exactly the YAML
// range at qpos[i] / qvel[i], and actuator i is a gear-1 motor named after and driving it with
// ctrlrange = +-torque_Nm.
void expect_robot_matches_yaml(const mjModel& m, const Description& desc) {
  ASSERT_EQ(m.nu, desc.n_joints()) << "one actuator per YAML joint, nothing else";
  for (int i = 0; i < desc.n_joints(); ++i) {
    const auto& joint = desc.joints[static_cast<std::size_t>(i)];
    SCOPED_TRACE("joint " + joint.name);
    const int j = joint_id(m, joint.name);
    ASSERT_GE(j, 0) << "YAML joint missing from the model";
    EXPECT_EQ(m.jnt_type[j], mjJNT_HINGE);
    EXPECT_EQ(m.jnt_qposadr[j], i) << "robot joints lead qpos in YAML order";
    EXPECT_EQ(m.jnt_dofadr[j], i) << "robot joints lead qvel in YAML order";
    EXPECT_EQ(static_cast<int>(m.jnt_limited[j]), 1)
        << "MuJoCo 2.2.2 ignores a range without limited=\"true\"";
    EXPECT_NEAR(m.jnt_range[2 * j], joint.limits.position_min_rad, kRangeTolerance_rad);
    EXPECT_NEAR(m.jnt_range[2 * j + 1], joint.limits.position_max_rad, kRangeTolerance_rad);

    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, joint.name.c_str());
    ASSERT_EQ(a, i) << "actuator named after the joint, in YAML joint order";
    EXPECT_EQ(m.actuator_trntype[a], mjTRN_JOINT);
    EXPECT_EQ(m.actuator_trnid[2 * a], j);
    EXPECT_EQ(m.actuator_dyntype[a], mjDYN_NONE) << "a plain torque motor";
    EXPECT_EQ(m.actuator_gaintype[a], mjGAIN_FIXED);
    EXPECT_EQ(m.actuator_biastype[a], mjBIAS_NONE);
    EXPECT_DOUBLE_EQ(m.actuator_gainprm[a * mjNGAIN], 1.0);
    EXPECT_DOUBLE_EQ(m.actuator_gear[a * 6], 1.0);
    EXPECT_EQ(static_cast<int>(m.actuator_ctrllimited[a]), 1);
    EXPECT_NEAR(m.actuator_ctrlrange[2 * a], -joint.limits.torque_Nm, kTorqueTolerance_Nm);
    EXPECT_NEAR(m.actuator_ctrlrange[2 * a + 1], joint.limits.torque_Nm, kTorqueTolerance_Nm);
  }
}

// Puts every YAML joint at home_rad and every other joint at its reference, then satisfies the
// joint equalities (the pincer's mirrored finger), then runs mj_forward.
void set_home(const mjModel& m, mjData& d, const Description& desc) {
  mj_resetData(&m, &d);
  for (const auto& joint : desc.joints) {
    const int j = joint_id(m, joint.name);  // a missing joint is reported by the YAML check
    if (j >= 0) d.qpos[m.jnt_qposadr[j]] = joint.home_rad;
  }
  mtrf::sim::satisfy_joint_equalities(m, d);
  mj_forward(&m, &d);
}

// Passive holding torque: ctrl = the bias force (gravity, plus Coriolis which is zero at rest) of
// each actuated joint, clamped to ctrlrange. No feedback on position: nothing corrects a drift.
void apply_gravity_compensation(const mjModel& m, mjData& d) {
  for (int a = 0; a < m.nu; ++a) {
    const double tau = d.qfrc_bias[m.jnt_dofadr[m.actuator_trnid[2 * a]]];
    d.ctrl[a] = std::clamp(tau, m.actuator_ctrlrange[2 * a], m.actuator_ctrlrange[2 * a + 1]);
  }
}

bool state_is_finite(const mjModel& m, const mjData& d) {
  for (int i = 0; i < m.nq; ++i) {
    if (!std::isfinite(d.qpos[i])) return false;
  }
  for (int i = 0; i < m.nv; ++i) {
    if (!std::isfinite(d.qvel[i])) return false;
  }
  return true;
}

std::string warning_counts(const mjData& d) {
  std::string text;
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d.warning[w].number != 0) {
      text += "warning " + std::to_string(w) + " raised " + std::to_string(d.warning[w].number) +
              " times; ";
    }
  }
  for (const auto& message : mtrf::test::mujoco_warnings()) text += message + "; ";
  return text;
}

std::array<double, 3> site_position(const mjModel& m, const mjData& d, const std::string& site) {
  const int s = mj_name2id(&m, mjOBJ_SITE, site.c_str());
  if (s < 0) return {NAN, NAN, NAN};
  return {d.site_xpos[3 * s], d.site_xpos[3 * s + 1], d.site_xpos[3 * s + 2]};
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// --------------------------------------------------------------------------------------------
// Robot models on their own (what rt_controller loads for IK and gravity compensation).

struct RobotCase {
  std::string name;
  std::string yaml;  // relative to the repository root
};

void PrintTo(const RobotCase& robot, std::ostream* os) {
  *os << robot.name << " (" << robot.yaml << ")";
}

class RobotModelTest : public ::testing::TestWithParam<RobotCase> {
 protected:
  void SetUp() override {
    desc_ = load_yaml(GetParam().yaml);
    ASSERT_EQ(desc_.models.robot_mjcf, desc_.models.kinematics_mjcf)
        << "one MJCF serves physics and kinematics";
    model_ = mtrf::test::load_mjcf(desc_.resolve_path(desc_.models.robot_mjcf));
    data_.reset(mj_makeData(model_.get()));
  }
  mtrf::test::MujocoHandlerGuard guard_;
  Description desc_;
  ModelPtr model_;
  DataPtr data_;
};

TEST_P(RobotModelTest, JointsAndActuatorsMatchTheRobotYaml) {
  expect_robot_matches_yaml(*model_, desc_);
  EXPECT_EQ(model_->nu, desc_.n_joints());
}

TEST_P(RobotModelTest, EndEffectorSiteAtHomeIsInsideTheWorkspaceBox) {
  set_home(*model_, *data_, desc_);
  const auto ee = site_position(*model_, *data_, desc_.ee_site);
  for (int axis = 0; axis < 3; ++axis) {
    const auto i = static_cast<std::size_t>(axis);
    EXPECT_GT(ee[i], desc_.workspace.min_m[i]) << desc_.ee_site << " axis " << axis;
    EXPECT_LT(ee[i], desc_.workspace.max_m[i]) << desc_.ee_site << " axis " << axis;
  }
}

TEST_P(RobotModelTest, GravityTorqueAtHomeIsUnderHalfOfEachTorqueLimit) {
  set_home(*model_, *data_, desc_);
  for (const auto& joint : desc_.joints) {
    const double tau_g = data_->qfrc_bias[model_->jnt_dofadr[joint_id(*model_, joint.name)]];
    EXPECT_LT(std::abs(tau_g), 0.5 * joint.limits.torque_Nm) << joint.name;
  }
}

TEST_P(RobotModelTest, HoldsHomeForTenSecondsUnderGravityCompensation) {
  set_home(*model_, *data_, desc_);
  const auto ee_home = site_position(*model_, *data_, desc_.ee_site);
  const int steps = static_cast<int>(std::lround(kPassiveDuration_s / model_->opt.timestep));
  for (int k = 0; k < steps; ++k) {
    apply_gravity_compensation(*model_, *data_);
    mj_step(model_.get(), data_.get());
  }
  ASSERT_TRUE(state_is_finite(*model_, *data_));
  EXPECT_EQ(warning_counts(*data_), "");
  EXPECT_LT(distance(site_position(*model_, *data_, desc_.ee_site), ee_home), kHoldDrift_m);
}

// The controller's joint PD (docs/design.md §6: tau = kp (q* - q) - kd qd + tau_ff, gravity as
// tau_ff, torque clamped) with the YAML gains must be stable on this model at the 1 kHz control
// rate: from 0.1 rad off home on every joint, every joint settles back within 3 s.
TEST_P(RobotModelTest, YamlJointPdGainsSettleEveryJointFromAPerturbedStart) {
  set_home(*model_, *data_, desc_);
  std::vector<double> q_home;
  for (const auto& joint : desc_.joints) {
    q_home.push_back(joint.home_rad);
    const int adr = model_->jnt_qposadr[joint_id(*model_, joint.name)];
    const double toward_centre =
        joint.home_rad < 0.5 * (joint.limits.position_min_rad + joint.limits.position_max_rad)
            ? 1.0
            : -1.0;
    data_->qpos[adr] += 0.1 * toward_centre;
  }
  mtrf::sim::satisfy_joint_equalities(*model_, *data_);  // a coupled finger moves with its joint
  mj_forward(model_.get(), data_.get());
  const int steps = static_cast<int>(std::lround(3.0 / model_->opt.timestep));
  double peak_speed_rad_s = 0.0;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < desc_.n_joints(); ++i) {
      const auto& joint = desc_.joints[static_cast<std::size_t>(i)];
      const int j = joint_id(*model_, joint.name);
      const double q = data_->qpos[model_->jnt_qposadr[j]];
      const double qd = data_->qvel[model_->jnt_dofadr[j]];
      const double tau = joint.gains.kp_Nm_per_rad * (q_home[static_cast<std::size_t>(i)] - q) -
                         joint.gains.kd_Nm_s_per_rad * qd + data_->qfrc_bias[model_->jnt_dofadr[j]];
      data_->ctrl[i] = std::clamp(tau, -joint.limits.torque_Nm, joint.limits.torque_Nm);
      peak_speed_rad_s = std::max(peak_speed_rad_s, std::abs(qd));
    }
    mj_step(model_.get(), data_.get());
  }
  ASSERT_TRUE(state_is_finite(*model_, *data_));
  EXPECT_EQ(warning_counts(*data_), "");
  EXPECT_LT(peak_speed_rad_s, 3.0) << "a 0.1 rad step must not whip any joint";
  for (int i = 0; i < desc_.n_joints(); ++i) {
    const auto& joint = desc_.joints[static_cast<std::size_t>(i)];
    const double q = data_->qpos[model_->jnt_qposadr[joint_id(*model_, joint.name)]];
    EXPECT_NEAR(q, joint.home_rad, 0.005) << joint.name;
    EXPECT_LT(std::abs(data_->qvel[model_->jnt_dofadr[joint_id(*model_, joint.name)]]), 0.01)
        << joint.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, RobotModelTest,
    ::testing::Values(RobotCase{"dhand_sawyer", "config/robots/dhand_sawyer.yaml"},
                      RobotCase{"pincer", "config/robots/pincer.yaml"},
                      RobotCase{"pincer_arm", "config/robots/pincer_arm.yaml"}),
    [](const auto& test_info) { return test_info.param.name; });

// --------------------------------------------------------------------------------------------
// Scenes (what sim_bridge loads): robot + arena + object + task props.

struct SceneCase {
  std::string name;
  std::string scene;  // relative to the repository root
  std::string yaml;
};

void PrintTo(const SceneCase& scene, std::ostream* os) {
  *os << scene.scene << " with " << scene.yaml;
}

class SceneTest : public ::testing::TestWithParam<SceneCase> {
 protected:
  void SetUp() override {
    desc_ = load_yaml(GetParam().yaml);
    model_ = mtrf::test::load_mjcf(source_path(GetParam().scene));
    data_.reset(mj_makeData(model_.get()));
    object_body_ = mj_name2id(model_.get(), mjOBJ_BODY, "object");
    arena_site_ = mj_name2id(model_.get(), mjOBJ_SITE, "arena_site");
    ASSERT_GE(object_body_, 0) << "scene has no body named 'object'";
    ASSERT_GE(arena_site_, 0) << "scene has no site named 'arena_site'";
    set_home(*model_, *data_, desc_);
  }

  std::array<double, 3> object_position() const {
    const double* p = data_->xpos + 3 * object_body_;
    return {p[0], p[1], p[2]};
  }

  // The object's centre is inside the arena's interior in x and y and not below the table top
  // (arena_site is a box site: centre and half sizes of the interior, its bottom the table top).
  ::testing::AssertionResult object_inside_arena() const {
    const auto p = object_position();
    const double* c = data_->site_xpos + 3 * arena_site_;
    const double* half = model_->site_size + 3 * arena_site_;
    const bool inside = std::abs(p[0] - c[0]) < half[0] && std::abs(p[1] - c[1]) < half[1] &&
                        p[2] > c[2] - half[2] - 0.005;
    if (inside) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "object at (" << p[0] << ", " << p[1] << ", " << p[2] << ") at t = " << data_->time
           << " s left the arena (centre " << c[0] << ", " << c[1] << ", " << c[2]
           << ", half sizes " << half[0] << ", " << half[1] << ", " << half[2] << ")";
  }

  // Runs kPassiveDuration_s. At every step the state must be finite (MuJoCo resets a diverged
  // state, with a warning, so the end state alone would not show it) and the object inside the
  // arena; afterwards no warning may have been raised.
  void run_passive(bool hold_with_gravity_compensation) {
    const int steps = static_cast<int>(std::lround(kPassiveDuration_s / model_->opt.timestep));
    for (int k = 0; k < steps; ++k) {
      if (hold_with_gravity_compensation) apply_gravity_compensation(*model_, *data_);
      mj_step(model_.get(), data_.get());
      ASSERT_TRUE(state_is_finite(*model_, *data_)) << "at t = " << data_->time << " s";
      ASSERT_TRUE(object_inside_arena());
    }
    EXPECT_EQ(warning_counts(*data_), "");
  }

  bool is_robot_body(int body) const {
    return mtrf::test::is_in_subtree(*model_, robot_root_body(*model_, desc_), body);
  }

  mtrf::test::MujocoHandlerGuard guard_;
  Description desc_;
  ModelPtr model_;
  DataPtr data_;
  int object_body_ = -1;
  int arena_site_ = -1;
};

TEST_P(SceneTest, NamesTheObjectItsSiteATargetTheArenaACameraAndRunsAtOneMillisecond) {
  const int free_joint = joint_id(*model_, "object_joint");
  ASSERT_GE(free_joint, 0);
  EXPECT_EQ(model_->jnt_type[free_joint], mjJNT_FREE);
  EXPECT_EQ(model_->jnt_bodyid[free_joint], object_body_);
  for (const char* site : {"object_site", "target_site", "arena_site"}) {
    EXPECT_GE(mj_name2id(model_.get(), mjOBJ_SITE, site), 0) << site;
  }
  EXPECT_EQ(model_->site_type[arena_site_], mjGEOM_BOX);
  EXPECT_GE(mj_name2id(model_.get(), mjOBJ_CAMERA, "scene_camera"), 0) << "camera for renders";
  EXPECT_DOUBLE_EQ(model_->opt.timestep, kTimestep_s);
  EXPECT_EQ(model_->opt.integrator, mjINT_EULER) << "Euler integrates joint damping implicitly";
}

TEST_P(SceneTest, ContainsTheRobotExactlyAsTheYamlDescribesIt) {
  expect_robot_matches_yaml(*model_, desc_);
  EXPECT_GE(mj_name2id(model_.get(), mjOBJ_SITE, desc_.ee_site.c_str()), 0) << desc_.ee_site;
  EXPECT_EQ(robot_root_body(*model_, desc_) >= 0
                ? model_->body_weldid[robot_root_body(*model_, desc_)]
                : -1,
            0)
      << "the robot's base is welded to the world at the origin";
}

TEST_P(SceneTest, AtHomeNothingTouchesTheRobotAndNothingPenetrates) {
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    const int body1 = model_->geom_bodyid[contact.geom1];
    const int body2 = model_->geom_bodyid[contact.geom2];
    const std::string pair = std::string(mj_id2name(model_.get(), mjOBJ_GEOM, contact.geom1)) +
                             " / " + mj_id2name(model_.get(), mjOBJ_GEOM, contact.geom2);
    EXPECT_FALSE(is_robot_body(body1) || is_robot_body(body2)) << pair;
    EXPECT_GT(contact.dist, -kPenetration_m) << pair;
  }
}

TEST_P(SceneTest, RobotNeverSelfCollidesButItsFingertipsTouchObjectsAndTheTable) {
  const mjModel& m = *model_;
  const int table = mj_name2id(&m, mjOBJ_GEOM, "table");
  ASSERT_GE(table, 0) << "scene has no geom named 'table'";
  std::vector<int> robot_geoms;
  std::vector<int> object_geoms;
  for (int g = 0; g < m.ngeom; ++g) {
    if (is_robot_body(m.geom_bodyid[g])) robot_geoms.push_back(g);
    if (m.geom_bodyid[g] == object_body_ && (m.geom_contype[g] | m.geom_conaffinity[g]) != 0) {
      object_geoms.push_back(g);
    }
  }
  ASSERT_FALSE(object_geoms.empty());
  int fingertip_geoms = 0;
  for (int g1 : robot_geoms) {
    for (int g2 : robot_geoms) {
      if (m.geom_bodyid[g1] == m.geom_bodyid[g2]) continue;
      EXPECT_FALSE(mtrf::test::bitmasks_allow_contact(m, g1, g2))
          << mj_id2name(&m, mjOBJ_GEOM, g1) << " / " << mj_id2name(&m, mjOBJ_GEOM, g2);
    }
    const int body = m.geom_bodyid[g1];
    const bool leaf = std::none_of(m.body_parentid + 1, m.body_parentid + m.nbody,
                                   [body](int parent) { return parent == body; });
    // A leaf whose geom touches nothing (the pincer's motor pulleys) is not a fingertip.
    if (!leaf || (m.geom_contype[g1] | m.geom_conaffinity[g1]) == 0) continue;
    ++fingertip_geoms;
    EXPECT_TRUE(mtrf::test::bitmasks_allow_contact(m, g1, table)) << mj_id2name(&m, mjOBJ_GEOM, g1);
    for (int g2 : object_geoms) {
      EXPECT_TRUE(mtrf::test::bitmasks_allow_contact(m, g1, g2))
          << mj_id2name(&m, mjOBJ_GEOM, g1) << " / " << mj_id2name(&m, mjOBJ_GEOM, g2);
    }
  }
  EXPECT_GE(fingertip_geoms, 2);
}

TEST_P(SceneTest, HoldsHomeForTenSecondsUnderGravityCompensationWithTheObjectAtRest) {
  const auto ee_home = site_position(*model_, *data_, desc_.ee_site);
  const auto object_start = object_position();
  run_passive(/*hold_with_gravity_compensation=*/true);
  EXPECT_LT(distance(site_position(*model_, *data_, desc_.ee_site), ee_home), kHoldDrift_m);
  EXPECT_LT(distance(object_position(), object_start), kObjectRestDrift_m);
}

TEST_P(SceneTest, CollapsesLimpForTenSecondsWithoutWarningsOrLeavingTheJointLimits) {
  run_passive(/*hold_with_gravity_compensation=*/false);
  for (const auto& joint : desc_.joints) {
    const double q = data_->qpos[model_->jnt_qposadr[joint_id(*model_, joint.name)]];
    EXPECT_GT(q, joint.limits.position_min_rad - kLimitOvershoot_rad) << joint.name;
    EXPECT_LT(q, joint.limits.position_max_rad + kLimitOvershoot_rad) << joint.name;
  }
}

TEST_P(SceneTest, ObjectThrownAtTheWallsStaysInsideTheArena) {
  // Lift the object 0.15 m and throw it at 1.5 m/s toward the +x/+y corner, spinning.
  const int free_joint = joint_id(*model_, "object_joint");
  ASSERT_GE(free_joint, 0);
  double* qpos = data_->qpos + model_->jnt_qposadr[free_joint];
  double* qvel = data_->qvel + model_->jnt_dofadr[free_joint];
  qpos[2] += 0.15;
  qvel[0] = 1.5 * std::sqrt(0.5);
  qvel[1] = 1.5 * std::sqrt(0.5);
  qvel[3] = 3.0;
  qvel[5] = 5.0;
  mj_forward(model_.get(), data_.get());
  run_passive(/*hold_with_gravity_compensation=*/true);
}

INSTANTIATE_TEST_SUITE_P(
    Models, SceneTest,
    ::testing::Values(
        SceneCase{"valve", "models/scenes/valve.xml", "config/robots/dhand_sawyer.yaml"},
        SceneCase{"pipe", "models/scenes/pipe.xml", "config/robots/dhand_sawyer.yaml"},
        SceneCase{"lightbulb", "models/scenes/lightbulb.xml", "config/robots/dhand_sawyer.yaml"},
        SceneCase{"basketball", "models/scenes/basketball.xml", "config/robots/dhand_sawyer.yaml"},
        SceneCase{"pincer_drawer", "models/scenes/pincer_drawer.xml", "config/robots/pincer.yaml"},
        SceneCase{"pincer_arm_drawer", "models/scenes/pincer_arm_drawer.xml",
                  "config/robots/pincer_arm.yaml"}),
    [](const auto& test_info) { return test_info.param.name; });

// The pincer scene's fence (walls, corner cuts, base collar, drawer rails) and the drawer's frame
// stop the block but not the pincer, which works in a layer above them; the knob and its post stay
// solid for both (models/scenes/pincer_arm_drawer.xml: with a solid fence, training lost thousands
// of steps with a finger pressed on a wall, every action moving nothing). And the block, once
// placed inside a wall, is pushed out of it by the next step's contact.
TEST(PincerDrawerScene, TheFenceAndTheDrawerFrameStopTheBlockButNotThePincer) {
  mtrf::test::MujocoHandlerGuard guard;
  const ModelPtr model = mtrf::test::load_mjcf(source_path("models/scenes/pincer_arm_drawer.xml"));
  const mjModel& m = *model;
  ASSERT_EQ(m.npair, 0) << "explicit contact pairs would bypass the bitmasks";
  const auto geom = [&](const char* name) {
    const int id = mj_name2id(&m, mjOBJ_GEOM, name);
    EXPECT_GE(id, 0) << name;
    return id;
  };
  const int block = mj_name2id(&m, mjOBJ_BODY, "object");
  const int pincer = mj_name2id(&m, mjOBJ_BODY, "pincer_base");
  ASSERT_GE(block, 0);
  ASSERT_GE(pincer, 0);
  std::vector<int> block_geoms, pincer_geoms;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] == block) block_geoms.push_back(g);
    if (mtrf::test::is_in_subtree(m, pincer, m.geom_bodyid[g])) pincer_geoms.push_back(g);
  }
  ASSERT_FALSE(block_geoms.empty());
  ASSERT_GE(pincer_geoms.size(), 7u);  // base, three links, crossbar, two fingers
  const auto touches = [&](const std::vector<int>& geoms, int other) {
    return std::any_of(geoms.begin(), geoms.end(),
                       [&](int g) { return mtrf::test::bitmasks_allow_contact(m, g, other); });
  };
  for (const char* name :
       {"wall_back", "wall_front", "wall_left", "wall_right", "base_collar",
        "wall_corner_back_left", "wall_corner_back_right", "wall_corner_front_left",
        "wall_corner_front_right", "wall_behind_drawer", "drawer_rail_left", "drawer_rail_right",
        "drawer_back", "drawer_side_left", "drawer_side_right"}) {
    const int g = geom(name);
    EXPECT_TRUE(touches(block_geoms, g)) << name << " must stop the block";
    EXPECT_FALSE(touches(pincer_geoms, g)) << name << " must let the pincer pass";
  }
  for (const char* name : {"drawer_handle", "drawer_handle_post", "table"}) {
    EXPECT_TRUE(touches(block_geoms, geom(name))) << name;
  }
  for (const char* name : {"drawer_handle", "drawer_handle_post"}) {
    const int g = geom(name);
    const int left = geom("pincer_finger_left_geom"), right = geom("pincer_finger_right_geom");
    EXPECT_TRUE(mtrf::test::bitmasks_allow_contact(m, left, g)) << name;
    EXPECT_TRUE(mtrf::test::bitmasks_allow_contact(m, right, g)) << name;
  }

  // Physically: the block set 1 cm into the left wall (inner face y = 0.38 m) is pushed back out.
  const DataPtr data(mj_makeData(model.get()));
  const int adr = m.jnt_qposadr[m.body_jntadr[block]];
  data->qpos[adr + 0] = 0.0;
  data->qpos[adr + 1] = 0.37;  // block half-size 0.02: its face 0.01 m inside the wall
  mj_forward(model.get(), data.get());
  for (int k = 0; k < 200; ++k) mj_step(model.get(), data.get());
  EXPECT_LE(data->qpos[adr + 1], 0.38 - 0.02 + 0.002) << "the block's centre after 0.2 s";
}

// The qpos address of the named joint (a missing joint fails the test).
int joint_qpos_address(const mjModel& m, const char* joint) {
  const int id = mj_name2id(&m, mjOBJ_JOINT, joint);
  EXPECT_GE(id, 0) << joint;
  return id < 0 ? 0 : m.jnt_qposadr[id];
}

// The 2D pincer's gripper passes through the fence and the drawer's frame (they stop the puck
// only: models/scenes/pincer_drawer.xml), so it can press a puck into them with its full drive
// torque (3 N m through 0.05 m/rad: 60 N). The fault: a puck pressed through a wall and off the
// table. The reaction wanted, over 1 s of pressing with the palm into the back wall, with a
// finger's outside into a side wall and with the palm into the closed drawer's back wall: the
// stiff fence lets the puck in by at most 3 mm at the impact and 1 mm once pressed (after
// 0.2 s), the puck stays on the table top (its centre within 10 mm of its resting height), and
// the drawer's closed stop holds the drawer within 2 mm.
TEST(PincerDrawerScene, APuckPressedByTheGripperAtFullTorqueStaysOutOfTheFenceAndTheDrawer) {
  mtrf::test::MujocoHandlerGuard guard;
  const ModelPtr model = mtrf::test::load_mjcf(source_path("models/scenes/pincer_drawer.xml"));
  const mjModel& m = *model;
  const auto qadr = [&](const char* joint) { return joint_qpos_address(m, joint); };
  const auto actuator = [&](const char* name) { return mj_name2id(&m, mjOBJ_ACTUATOR, name); };
  struct Case {
    const char* what;
    double puck_x, puck_y, site_x, site_y;
    const char* pushing;  // the drive pushing at full torque
    int axis;             // the puck coordinate pressed (0 x, 1 y)
    double face_m;        // the puck's centre against the wall
  };
  constexpr double kRatio = 0.05, kPuckR = 0.025;
  const Case cases[] = {{"palm into the back wall", 0.0, 0.17, 0.0, 0.17 - kPuckR - 0.031,
                         "y_drive", 1, 0.2 - kPuckR},
                        {"finger's outside into the right wall", 0.17, 0.0, 0.17 - kPuckR - 0.054,
                         0.0, "x_drive", 0, 0.2 - kPuckR},
                        {"palm into the closed drawer's back wall", 0.125, 0.13, 0.125,
                         0.13 - kPuckR - 0.031, "y_drive", 1, 0.175 - kPuckR}};
  for (const Case& c : cases) {
    const DataPtr data(mj_makeData(model.get()));
    mjData& d = *data;
    d.qpos[qadr("x_drive")] = c.site_x / kRatio;
    d.qpos[qadr("y_drive")] = c.site_y / kRatio;
    d.qpos[qadr("pincer")] = 0.78;
    const int puck = qadr("object_joint");
    d.qpos[puck + 0] = c.puck_x;
    d.qpos[puck + 1] = c.puck_y;
    d.qpos[puck + 2] = kPuckR;
    mtrf::sim::satisfy_joint_equalities(m, d);
    mj_forward(&m, &d);
    double worst = -1.0, settled = -1.0, z_off = 0.0, drawer_min = 1.0;
    for (int k = 0; k < 1000; ++k) {
      d.ctrl[actuator(c.pushing)] = 3.0;
      d.ctrl[actuator("pincer")] = 0.3;  // jaws held open
      mj_step(&m, &d);
      const double into_m = d.qpos[puck + c.axis] - c.face_m;
      worst = std::max(worst, into_m);
      if (k >= 200) settled = std::max(settled, into_m);
      z_off = std::max(z_off, std::abs(d.qpos[puck + 2] - kPuckR));
      drawer_min = std::min(drawer_min, d.qpos[qadr("drawer_slide")]);
    }
    std::printf("[ pincer fence ] %s: into it by %.2f mm at most, %.2f mm pressed\n", c.what,
                1000 * worst, 1000 * settled);
    EXPECT_LE(worst, 0.003) << c.what;
    EXPECT_LE(settled, 0.001) << c.what;
    EXPECT_LE(z_off, 0.01) << c.what << ": the puck left the table top";
    EXPECT_GE(drawer_min, -0.002) << c.what << ": the drawer past its closed stop";
    EXPECT_EQ(warning_counts(d), "") << c.what;
  }
}

// The open jaws' stops against the gantry's full push (3 N m through 0.05 m/rad: 60 N): the puck
// between the open jaws, against the right wall, and the x drive pushing the gripper into it, so
// that the left finger's inside presses the puck into the wall and the puck presses the finger
// outward. The fault: the jaws forced past their hard range (0.8 rad), a position_hard_limit
// FAULT the controller cannot reset. The reaction wanted over 1 s: the jaws' motor angle stays
// inside its hard range; and the jaws opening onto their stop by themselves at up to 1.5 x their
// velocity limit stay 0.02 rad inside it.
TEST(PincerDrawerScene, TheOpenJawsStopsHoldAFingerPressedOrSlammedOutwardAtFullTorque) {
  mtrf::test::MujocoHandlerGuard guard;
  const ModelPtr model = mtrf::test::load_mjcf(source_path("models/scenes/pincer_drawer.xml"));
  const mjModel& m = *model;
  const auto qadr = [&](const char* joint) { return joint_qpos_address(m, joint); };
  const auto actuator = [&](const char* name) { return mj_name2id(&m, mjOBJ_ACTUATOR, name); };
  constexpr double kRatio = 0.05, kPuckR = 0.025, kHardMax = 0.8;
  const DataPtr data(mj_makeData(model.get()));
  mjData& d = *data;
  // The puck's centre against the right wall (x = 0.175); the left finger's inner face (0.045 m
  // off the axis at 0.78 rad: 0.005 + 0.05 x 0.78) at the puck's left edge.
  d.qpos[qadr("x_drive")] = (0.175 - kPuckR + 0.005 + kRatio * 0.78) / kRatio;
  d.qpos[qadr("y_drive")] = 0.0;
  d.qpos[qadr("pincer")] = 0.78;
  const int puck = qadr("object_joint");
  d.qpos[puck + 0] = 0.175;
  d.qpos[puck + 1] = 0.0;
  d.qpos[puck + 2] = kPuckR;
  mtrf::sim::satisfy_joint_equalities(m, d);
  mj_forward(&m, &d);
  double widest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    d.ctrl[actuator("x_drive")] = 3.0;
    d.ctrl[actuator("pincer")] = 0.3;  // jaws held open
    mj_step(&m, &d);
    widest = std::max(widest, d.qpos[qadr("pincer")]);
  }
  std::printf("[ pincer jaws ] pressed outward at full torque: opened to %.4f rad\n", widest);
  EXPECT_LE(widest, kHardMax);
  EXPECT_EQ(warning_counts(d), "");

  // The same finger slammed outward: the handle post between the open jaws, the gripper moving
  // -x at the drive's velocity limit (8 rad/s: 0.4 m/s) and pushed on at full torque, so that the
  // right finger's inside hits the post (the drawer closed: the post at (0.245, 0.062)).
  const DataPtr slam(mj_makeData(model.get()));
  mjData& e = *slam;
  e.qpos[qadr("x_drive")] = (0.245 - 0.02) / kRatio;
  e.qpos[qadr("y_drive")] = 0.062 / kRatio;
  e.qpos[qadr("pincer")] = 0.78;
  mtrf::sim::satisfy_joint_equalities(m, e);
  e.qvel[m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "x_drive")]] = -8.0;
  e.qvel[m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "x_axis")]] = -8.0 * kRatio;
  mj_forward(&m, &e);
  double slammed = 0.0;
  for (int k = 0; k < 500; ++k) {
    e.ctrl[actuator("x_drive")] = -3.0;
    e.ctrl[actuator("pincer")] = 0.3;
    mj_step(&m, &e);
    slammed = std::max(slammed, e.qpos[qadr("pincer")]);
  }
  std::printf("[ pincer jaws ] slammed onto the handle post: opened to %.4f rad\n", slammed);
  EXPECT_LE(slammed, kHardMax);
  EXPECT_EQ(warning_counts(e), "");

  // The jaws opening by themselves onto their stop at full torque (1 N m), from 0.7 rad at up
  // to 1.5 x their velocity limit (21 rad/s, where velocity_limit faults).
  for (const double from_rad_s : {0.0, 7.0, 14.0, 21.0}) {
    const DataPtr open(mj_makeData(model.get()));
    mjData& o = *open;
    o.qpos[qadr("pincer")] = 0.7;
    mtrf::sim::satisfy_joint_equalities(m, o);
    for (const char* j : {"pincer", "finger_left", "finger_right"}) {
      const double ratio = std::string(j) == "pincer" ? 1.0 : kRatio;
      o.qvel[m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, j)]] = ratio * from_rad_s;
    }
    mj_forward(&m, &o);
    double peak = 0.0;
    for (int k = 0; k < 300; ++k) {
      o.ctrl[actuator("pincer")] = 1.0;
      mj_step(&m, &o);
      peak = std::max(peak, o.qpos[qadr("pincer")]);
    }
    std::printf("[ pincer jaws ] opened at %.0f rad/s onto the stop: peak %.4f rad\n", from_rad_s,
                peak);
    EXPECT_LE(peak, kHardMax - 0.02) << from_rad_s << " rad/s";
  }
}

// The harness itself: a MuJoCo error must be reported, not kill the test binary (docs/design.md §3:
// the default mju_error handler calls exit()), and a warning must be seen by the checks above.
TEST(MujocoHarness, AnEngineErrorThrowsInsteadOfExiting) {
  mtrf::test::MujocoHandlerGuard guard;
  EXPECT_THROW(mju_error("raised by the test"), std::runtime_error);
}

TEST(MujocoHarness, AWarningIsRecordedAndFailsTheWarningCheck) {
  mtrf::test::MujocoHandlerGuard guard;
  ModelPtr model = mtrf::test::load_mjcf(source_path("models/pincer_arm/robot.xml"));
  DataPtr data(mj_makeData(model.get()));
  data->qpos[0] = NAN;  // mj_step reports mjWARN_BADQPOS and resets the state
  mj_step(model.get(), data.get());
  EXPECT_GT(data->warning[mjWARN_BADQPOS].number, 0);
  EXPECT_NE(warning_counts(*data), "");
  EXPECT_EQ(mtrf::test::mujoco_warnings().size(), 1u);
}

TEST(MujocoHarness, AMissingOrBrokenModelFileIsReportedWithItsPath) {
  mtrf::test::MujocoHandlerGuard guard;
  const std::string missing = source_path("models/scenes/does_not_exist.xml");
  try {
    mtrf::test::load_mjcf(missing);
    ADD_FAILURE() << "loading a missing file did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string broken = std::string(MTRF_BINARY_DIR) + "/sim_models_tests_broken.xml";
  {
    std::ofstream out(broken);
    out << "<mujoco><actuator><motor joint=\"no_such_joint\"/></actuator></mujoco>\n";
  }
  EXPECT_THROW(mtrf::test::load_mjcf(broken), std::runtime_error);
  std::remove(broken.c_str());
}

}  // namespace
