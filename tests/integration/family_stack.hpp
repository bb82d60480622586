#pragma once
// A scripted host on the real stack for one task family: sim_bridge (the family's scene) and
// rt_controller as processes, lockstep, over UDP multicast inside scripts/netns-run, and a
// RobotEnv that drives them through the family's own definitions: TaskFamily::state() reads
// every observation, and every command is TaskFamily::action() of an action in [-1, 1]^A.
// A testing::Host watches STATE for joints beyond their hard range and torques beyond their
// limit. MTRF_PINCER_TRACE=1 prints every step.

#include <array>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host_fixture.hpp"
#include "mtrf/host/robot_env.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf::testing {

class FamilyStack {
 public:
  // `family`: a family name (its YAML, robot and scene from the source tree); `tag` names the
  // processes' logs.
  FamilyStack(const std::string& family, const std::string& tag)
      : root_(MTRF_SOURCE_DIR),
        family_(host::make_family(family, root_ + "/host_learner/config/families")),
        robot_file_(root_ + "/" + family_->robot_file()),
        description_(robot::load_description(robot_file_)),
        sim_({MTRF_SIM_BRIDGE, "--robot", robot_file_, "--scene",
              root_ + "/" + family_->scene_file(), "--lockstep", "--seed", "5", "--lcm-url", kUrl},
             log_path(tag + "_sim")),
        ctrl_({MTRF_RT_CONTROLLER, "--robot", robot_file_, "--bus", "shm", "--lockstep",
               "--no-auth", "--lcm-url", kUrl},
              log_path(tag + "_ctrl")),
        monitor_(description_),
        env_(robot::to_message_layout(description_), host::RobotEnvConfig{description_.id,
                                                                          kUrl,
                                                                          msg::AuthKey::disabled(),
                                                                          std::chrono::seconds(10),
                                                                          {},
                                                                          {}}) {}
  ~FamilyStack() {
    using namespace std::chrono_literals;
    ctrl_.signal(SIGTERM);
    ctrl_.wait_exit(5s);
    sim_.signal(SIGTERM);
    sim_.wait_exit(5s);
  }
  FamilyStack(const FamilyStack&) = delete;
  FamilyStack& operator=(const FamilyStack&) = delete;

  void start() {
    env_.start_session(1);
    obs_ = env_.next_observation();
    env_.wait_until([&] { return env_.bodies().drawer_valid; }, "drawer mocap");
    state_ = family_->state(obs_, env_.bodies());
  }
  // One policy step: the family maps `a` for `task` onto an action_t, the controller applies it
  // for one policy period, and the next observation becomes the state.
  void step(int task, std::span<const float> a) {
    using namespace std::chrono_literals;
    env_.send_action(obs_, family_->action(task, obs_, a, 0));
    obs_ = env_.next_observation();
    state_ = family_->state(obs_, env_.bodies());
    for (int i = 0; i < 40; ++i) monitor_.spin(0ms);
    ++steps_;
    if (std::getenv("MTRF_PINCER_TRACE") != nullptr) {
      std::cout << steps_ << " t" << task << " a";
      for (float v : a) std::cout << ' ' << v;
      std::cout << " | site " << state_.hand_pos_m[0] << ' ' << state_.hand_pos_m[1] << " yaw "
                << state_.wrist_rot_x_rad << " open " << state_.hand_q_rad[0] << " | object "
                << state_.obj_pos_m[0] << ' ' << state_.obj_pos_m[1] << ' ' << state_.obj_pos_m[2]
                << " | drawer " << state_.drawer_open_m << " | q";
      for (double q : obs_.q) std::cout << ' ' << q;
      std::cout << '\n';
    }
  }

  // `steps` saturated random actions (each component -1 or +1, drawn every 3 steps from a fixed
  // seed, the task cycling through the first three): the controller must never fault and every
  // joint must stay inside its hard range. Prints each joint's closest approach to it.
  void expect_saturated_random_actions_never_fault(int steps) {
    std::mt19937 rng(7);
    std::bernoulli_distribution coin(0.5);
    std::vector<float> a(static_cast<std::size_t>(family_->act_dim()));
    try {
      for (int k = 0; k < steps; ++k) {
        if (k % 3 == 0) {
          for (auto& v : a) v = coin(rng) ? 1.0F : -1.0F;
        }
        step(k % 3, a);
      }
    } catch (const host::RobotError& e) {
      ADD_FAILURE() << "at step " << steps_ << ": " << e.what();
    }
    for (const auto& e : monitor_.events) std::cout << "event: " << e << '\n';
    EXPECT_EQ(steps_, steps);
    EXPECT_EQ(monitor_.worst_position_excess_rad, 0.0) << monitor_.worst_joint;
    for (std::size_t j = 0; j < description_.joints.size(); ++j) {
      std::cout << "joint " << j << " nearest to its hard range: " << monitor_.nearest_limit_of(j)
                << " rad\n";
    }
  }

  host::TaskFamily& family() { return *family_; }
  const robot::Description& description() const { return description_; }
  const observation_t& observation() const { return obs_; }
  const host::TaskState& state() const { return state_; }
  Host& monitor() { return monitor_; }
  int steps() const { return steps_; }
  std::string logs() { return "--- controller:\n" + ctrl_.log() + "--- sim:\n" + sim_.log(); }

 private:
  std::string root_;
  std::unique_ptr<host::TaskFamily> family_;
  std::string robot_file_;
  robot::Description description_;
  Process sim_, ctrl_;
  Host monitor_;
  host::RobotEnv env_;
  observation_t obs_{};
  host::TaskState state_;
  int steps_ = 0;
};

}  // namespace mtrf::testing
