// The controller's kinematic model of models/dhand_sawyer/robot.xml: damped-least-squares IK
// reaches random reachable poses, stays bounded and inside the soft limits where no exact answer
// exists, and the gravity feed-forward equals MuJoCo's own bias force at rest.

#include "mtrf/rt_controller/kinematic_model.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "mtrf/robot_description/loader.hpp"

namespace mtrf::rt {
namespace {

class KinematicModelTest : public ::testing::Test {
 protected:
  KinematicModelTest()
      : d(robot::load_description(std::string(MTRF_SOURCE_DIR) +
                                  "/config/robots/dhand_sawyer.yaml")),
        model(d.resolve_path(d.models.kinematics_mjcf), d),
        kin(model, d) {
    for (const auto& j : d.joints) home.push_back(j.home_rad);
  }
  static double angle_between(const Pose& a, const Pose& b) {
    double dot = 0;
    for (int i = 0; i < 4; ++i)
      dot += a.quat_wxyz[static_cast<std::size_t>(i)] * b.quat_wxyz[static_cast<std::size_t>(i)];
    return 2 * std::acos(std::min(1.0, std::abs(dot)));
  }
  static double distance(const Pose& a, const Pose& b) {
    return std::hypot(a.pos_m[0] - b.pos_m[0], a.pos_m[1] - b.pos_m[1], a.pos_m[2] - b.pos_m[2]);
  }
  robot::Description d;
  MjcfModel model;
  Kinematics kin;
  std::vector<double> home;
};

TEST_F(KinematicModelTest, MapsEveryDescriptionJoint) {
  EXPECT_EQ(model.n_joints(), d.joints.size());
  const Pose p = kin.ee_pose(home.data());
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(p.pos_m[static_cast<std::size_t>(i)], d.workspace.min_m[static_cast<std::size_t>(i)]);
    EXPECT_LE(p.pos_m[static_cast<std::size_t>(i)], d.workspace.max_m[static_cast<std::size_t>(i)]);
  }
}

TEST_F(KinematicModelTest, IkReachesRandomReachablePosesWithin1mmAnd0_01rad) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  int worst_iterations = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> q_goal = home;
    for (int j : d.arm_joints()) q_goal[static_cast<std::size_t>(j)] += u(rng);
    const Pose target = kin.ee_pose(q_goal.data());
    std::vector<double> q = home;
    const IkResult r = kin.solve(target, q.data());
    const Pose reached = kin.ee_pose(q.data());
    ASSERT_LT(distance(reached, target), 1e-3) << "trial " << trial;
    ASSERT_LT(angle_between(reached, target), 0.01) << "trial " << trial;
    EXPECT_TRUE(r.converged);
    worst_iterations = std::max(worst_iterations, r.iterations);
  }
  RecordProperty("worst_iterations", worst_iterations);
}

TEST_F(KinematicModelTest, IkPolicyStepsOf1cmConvergeInAFewIterations) {
  std::vector<double> q = home;
  Pose target = kin.ee_pose(q.data());
  for (int step = 0; step < 20; ++step) {
    target.pos_m[0] += 0.01;  // the released method's ~1 cm per policy step
    const IkResult r = kin.solve(target, q.data());
    ASSERT_TRUE(r.converged) << step;
    EXPECT_LE(r.iterations, 10) << step;
  }
}

TEST_F(KinematicModelTest, IkStaysBoundedAndInsideSoftLimitsForUnreachableTargets) {
  std::vector<double> q = home;
  Pose far = kin.ee_pose(q.data());
  far.pos_m = {3.0, 0.0, 0.5};  // beyond the arm's reach: the arm straightens (singular)
  const IkResult r = kin.solve(far, q.data());
  EXPECT_FALSE(r.converged);
  for (int j : d.arm_joints()) {
    const auto& l = d.joints[static_cast<std::size_t>(j)].limits;
    ASSERT_TRUE(std::isfinite(q[static_cast<std::size_t>(j)]));
    EXPECT_GE(q[static_cast<std::size_t>(j)], l.position_min_rad + l.soft_margin_rad - 1e-12);
    EXPECT_LE(q[static_cast<std::size_t>(j)], l.position_max_rad - l.soft_margin_rad + 1e-12);
  }
  // Solving again from the stretched pose back to home works: no state is corrupted.
  const Pose back = kin.ee_pose(home.data());
  const IkResult again = kin.solve(back, q.data());
  EXPECT_LT(again.position_error_m, 1e-3);
}

// The planar pincer (models/pincer_arm/robot.xml), its wrist on the soft stop, asked for a pose
// that needs the wrist 0.1 rad beyond it (the pose at wrist 2.05 rad, moved 1 cm): no joint values
// meet it, so the solver's weights decide what is given up. Orientation weighted 0.1 m/rad, the
// site misses by at most 1 cm and by less than half the miss of a solve that weighs yaw as
// position (1 m/rad: shoulder and elbow turn for the yaw; measured 2-26 mm against 0.7-9 mm).
// Either way the wrist stays on its stop. (The shipped pincer commands its joints directly, all of
// kind hand; here its shoulder, elbow and wrist are made kind arm, an IK on a planar arm.)
TEST(PincerKinematics, AWristOnItsStopLeavesThePositionToShoulderAndElbow) {
  robot::Description d =
      robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/pincer_arm.yaml");
  for (int j = 0; j < 3; ++j) d.joints[static_cast<std::size_t>(j)].kind = robot::JointKind::arm;
  const MjcfModel model(d.resolve_path(d.models.kinematics_mjcf), d);
  IkSettings unweighted;
  unweighted.orientation_weight_m_per_rad = 1.0;
  Kinematics kin(model, d), kin_unweighted(model, d, unweighted);
  const auto& wl = d.joints[2].limits;
  const double wrist_stop = wl.position_max_rad - wl.soft_margin_rad;
  double worst_miss_m = 0, worst_ratio = 0;
  for (const double dx : {0.01, -0.01}) {
    for (const double dy : {0.01, -0.01}) {
      const std::vector<double> beyond = {0.3, 1.2, wrist_stop + 0.1, 0.4};
      Pose target = kin.ee_pose(beyond.data());
      target.pos_m[0] += dx;
      target.pos_m[1] += dy;
      auto miss_m = [&](Kinematics& k) {
        std::vector<double> q = {0.3, 1.2, wrist_stop, 0.4};
        k.solve(target, q.data());
        EXPECT_LE(q[2], wrist_stop + 1e-12);
        const Pose reached = k.ee_pose(q.data());
        return std::hypot(reached.pos_m[0] - target.pos_m[0], reached.pos_m[1] - target.pos_m[1]);
      };
      const double weighted = miss_m(kin), as_position = miss_m(kin_unweighted);
      std::printf(
          "[ pincer ik] move (%+.2f, %+.2f) m: site miss %.2f mm at 0.1 m/rad, %.2f mm at "
          "1 m/rad\n",
          dx, dy, weighted * 1e3, as_position * 1e3);
      worst_miss_m = std::max(worst_miss_m, weighted);
      worst_ratio = std::max(worst_ratio, weighted / as_position);
    }
  }
  RecordProperty("worst_miss_mm", std::to_string(worst_miss_m * 1e3));
  EXPECT_LT(worst_miss_m, 0.01);
  EXPECT_LT(worst_ratio, 0.5);
}

// The 2D pincer's motors move its carriages through joint equalities (0.05 m/rad,
// models/pincer/robot.xml): the end-effector site the controller reports (ee_pose) and checks
// against the workspace (the RT gravity model's ee_position_rt) follows the motor angles.
TEST(PincerKinematics, TheSiteFollowsTheDrivesThroughTheirTransmissions) {
  const robot::Description d =
      robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/pincer.yaml");
  MjcfModel model(d.resolve_path(d.models.kinematics_mjcf), d);
  Kinematics kinematics(model, d);
  MujocoGravity gravity(model);
  for (const std::array<double, 3> q :
       {std::array<double, 3>{0.0, 0.0, 0.4}, std::array<double, 3>{2.0, -3.0, 0.1},
        std::array<double, 3>{-4.0, 4.0, 0.8}}) {
    const Pose p = kinematics.ee_pose(q.data());
    EXPECT_NEAR(p.pos_m[0], 0.05 * q[0], 1e-9);
    EXPECT_NEAR(p.pos_m[1], 0.05 * q[1], 1e-9);
    EXPECT_NEAR(p.pos_m[2], 0.035, 1e-9);
    double tau[3], rt_pos[3];
    gravity.gravity_rt(q.data(), tau);
    ASSERT_TRUE(gravity.ee_position_rt(rt_pos));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(rt_pos[i], p.pos_m[static_cast<std::size_t>(i)], 1e-12);
    for (double t : tau) EXPECT_NEAR(t, 0.0, 1e-9) << "gravity loads no axis of the flat stage";
  }
}

TEST_F(KinematicModelTest, GravityEqualsMujocosBiasForceAtRest) {
  MujocoGravity gravity(model);
  mjData* data = mj_makeData(model.model());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> tau(d.joints.size());
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q = home;
    for (double& x : q) x += u(rng);
    gravity.gravity_rt(q.data(), tau.data());
    for (std::size_t j = 0; j < q.size(); ++j) data->qpos[model.qpos_adr(j)] = q[j];
    mj_forward(model.model(), data);  // qvel = 0: qfrc_bias is gravity
    for (std::size_t j = 0; j < q.size(); ++j) {
      ASSERT_NEAR(tau[j], data->qfrc_bias[model.dof_adr(j)], 1e-9) << d.joints[j].name;
    }
  }
  gravity.gravity_rt(home.data(), tau.data());
  EXPECT_GT(std::abs(tau[1]), 5.0) << "the shoulder carries the arm";
  mj_deleteData(data);
}

// The RT end-effector Jacobian (RECOVERING's move into the box) is the derivative of the RT
// end-effector position: at 20 random poses, every arm column within 1e-6 m/rad of a central
// difference of 1e-6 rad.
TEST_F(KinematicModelTest, TheEndEffectorJacobianIsTheDerivativeOfItsPosition) {
  MujocoGravity gravity(model);
  const std::size_t n = d.joints.size();
  std::vector<double> tau(n), jacobian(3 * n);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q = home;
    for (int j : d.arm_joints()) q[static_cast<std::size_t>(j)] += u(rng);
    gravity.gravity_rt(q.data(), tau.data());
    ASSERT_TRUE(gravity.ee_jacobian_rt(jacobian.data()));
    for (int j : d.arm_joints()) {
      const auto c = static_cast<std::size_t>(j);
      constexpr double kStep = 1e-6;
      double plus[3], minus[3];
      std::vector<double> qp = q, qm = q;
      qp[c] += kStep;
      qm[c] -= kStep;
      gravity.gravity_rt(qp.data(), tau.data());
      gravity.ee_position_rt(plus);
      gravity.gravity_rt(qm.data(), tau.data());
      gravity.ee_position_rt(minus);
      for (std::size_t i = 0; i < 3; ++i)
        worst = std::max(worst, std::abs(jacobian[i * n + c] - (plus[i] - minus[i]) / (2 * kStep)));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST_F(KinematicModelTest, RefusesAModelWithoutTheDescriptionsJoints) {
  robot::Description other = d;
  other.joints[3].name = "no_such_joint";
  try {
    MjcfModel m(d.resolve_path(d.models.kinematics_mjcf), other);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no hinge joint 'no_such_joint'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mtrf::rt
