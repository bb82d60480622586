// Specification of sim_bridge's mocap bodies (mocap_bodies.hpp, docs/sim_bridge.md "Mocap
// bodies"): which scene bodies are published under which mocap_t body id, that the drawer's pose
// follows its slide joint, and that each body's noise is its own stream.

#include "mtrf/sim_bridge/mocap_bodies.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "mtrf/robot_description/loader.hpp"

namespace mtrf::sim {
namespace {

std::string path(const std::string& relative) {
  return std::string(MTRF_SOURCE_DIR) + "/" + relative;
}

// models/scenes/pincer_arm_drawer.xml: body `drawer` at (0.33, -0.06, 0) m when closed, turned
// 0.5 rad about z with its housing; drawer_slide opens it along its -x axis, 0 .. 0.14 m.
constexpr double kDrawerClosedX_m = 0.33, kDrawerClosedY_m = -0.06, kDrawerYaw_rad = 0.5,
                 kDrawerOpen_m = 0.14;

void set_slide(Simulation& sim, double opening_m) {
  const mjModel* m = sim.model();
  const int joint = mj_name2id(m, mjOBJ_JOINT, "drawer_slide");
  ASSERT_GE(joint, 0);
  sim.data()->qpos[m->jnt_qposadr[joint]] = opening_m;
  mj_forward(m, sim.data());
}

TEST(MocapBodies, PincerDrawerScenePublishesTheObjectAsBody0AndTheDrawerAsBody1) {
  const robot::Description d = robot::load_description(path("config/robots/pincer_arm.yaml"));
  Simulation sim(path("models/scenes/pincer_arm_drawer.xml"), d);
  MocapBodies mocap(sim, MocapConfig{}, 1);
  EXPECT_EQ(mocap.size(), 2U);
  EXPECT_TRUE(mocap.tracks(0));
  EXPECT_TRUE(mocap.tracks(1));
}

TEST(MocapBodies, HandArmSceneWithoutADrawerPublishesOnlyTheObject) {
  const robot::Description d = robot::load_description(path("config/robots/dhand_sawyer.yaml"));
  Simulation sim(path("models/scenes/valve.xml"), d);
  MocapBodies mocap(sim, MocapConfig{}, 1);
  EXPECT_EQ(mocap.size(), 1U);
  EXPECT_TRUE(mocap.tracks(0));
  EXPECT_FALSE(mocap.tracks(1));
}

TEST(MocapBodies, Body1PoseFollowsTheDrawerSlideAfterTheLatency) {
  const robot::Description d = robot::load_description(path("config/robots/pincer_arm.yaml"));
  Simulation sim(path("models/scenes/pincer_arm_drawer.xml"), d);
  const MocapConfig config{.noise_m = 0, .latency_s = 0.02, .dropout_probability = 0, .body_id = 0};
  MocapBodies mocap(sim, config, 1);
  for (int k = 0; k <= 4; ++k) {
    const double opening_m = kDrawerOpen_m * k / 4;
    set_slide(sim, opening_m);
    const double t_s = 0.01 * k;
    mocap.capture(sim, t_s, 0);
    EXPECT_FALSE(mocap.due(t_s + 0.019).has_value()) << "nothing before the 20 ms latency";
    int drawer_samples = 0;
    while (auto m = mocap.due(t_s + 0.02)) {
      if (m->body_id != 1) continue;
      ++drawer_samples;
      EXPECT_EQ(m->valid, 1);
      EXPECT_NEAR(m->pos[0], kDrawerClosedX_m - opening_m * std::cos(kDrawerYaw_rad), 1e-9)
          << "opening " << opening_m;
      EXPECT_NEAR(m->pos[1], kDrawerClosedY_m - opening_m * std::sin(kDrawerYaw_rad), 1e-9);
      EXPECT_NEAR(m->pos[2], 0.0, 1e-9);
      // A slide does not turn the drawer: its yaw stays the housing's.
      EXPECT_NEAR(m->quat[0], std::cos(kDrawerYaw_rad / 2), 1e-9);
      EXPECT_NEAR(m->quat[3], std::sin(kDrawerYaw_rad / 2), 1e-9);
    }
    EXPECT_EQ(drawer_samples, 1);
  }
}

TEST(MocapBodies, EachBodyHasItsOwnNoiseStreamAndTheObjectsIsThatOfALoneEmulator) {
  const robot::Description d = robot::load_description(path("config/robots/pincer_arm.yaml"));
  Simulation sim(path("models/scenes/pincer_arm_drawer.xml"), d);
  const MocapConfig config{
      .noise_m = 0.002, .latency_s = 0, .dropout_probability = 0.1, .body_id = 0};
  constexpr uint32_t kSeed = 7;
  MocapBodies mocap(sim, config, kSeed);
  MocapEmulator lone(config, kSeed);
  BodyPose object;
  ASSERT_TRUE(sim.body_pose("object", object));
  BodyPose drawer;
  ASSERT_TRUE(sim.body_pose("drawer", drawer));
  int differing = 0;
  for (int k = 0; k < 200; ++k) {
    mocap.capture(sim, 0.01 * k, 0);
    lone.capture(object, 0.01 * k, 0);
    const auto o = mocap.due(0.01 * k), w = mocap.due(0.01 * k), l = lone.due(0.01 * k);
    ASSERT_TRUE(o && w && l);
    ASSERT_EQ(o->body_id, 0);
    ASSERT_EQ(w->body_id, 1);
    // Bit-identical: lockstep runs with and without a drawer give the object the same samples.
    EXPECT_EQ(o->pos[0], l->pos[0]);
    EXPECT_EQ(o->valid, l->valid);
    const double object_noise = o->pos[0] - object.pos_m[0];
    const double drawer_noise = w->pos[0] - drawer.pos_m[0];
    if (std::abs(object_noise - drawer_noise) > 1e-9) ++differing;
  }
  EXPECT_EQ(differing, 200) << "the drawer's noise must not repeat the object's";
}

}  // namespace
}  // namespace mtrf::sim
