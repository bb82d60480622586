#pragma once
// The simulated robot inside the learning host's process, for training and evaluation in sim:
// the unchanged rt::Controller and its rt::Comms, the virtual motor firmware and the MuJoCo scene
// (sim::Plant), stepped in lockstep by rt::run_lockstep on one stack thread over loopback buses.
// It is what sim_bridge + rt_controller --lockstep are as two processes, without the per-cycle
// hand-over between them; the controller code, the lockstep order and the physics are the same,
// so for the same seed and actions the joint trajectories are bit-identical.
//
// The host reaches it exactly as a robot over LCM: a host::RobotEnv whose LCM is in-memory
// (LCM's memq provider) is joined to the controller's own in-memory LCM by this class. Every
// message is encoded, validated and gated as over UDP:
//   host -> robot  ACTION, COMMAND, SIM_COMMAND                    (RobotEnv's LCM -> the stack's)
//   robot -> host  OBS, CTRL_STATUS, MOCAP, SIM_STATE               (the stack's -> RobotEnv's)
// and, so lcm-spy and lcm-log see the run live, the telemetry is mirrored onto a UDP LCM:
//   OBS, STATE, CTRL_STATUS, SAFETY_EVENT, MOCAP, SIM_STATE and the host's TRAINING.
// Nothing that commands a robot (ACTION, COMMAND, SIM_COMMAND) is ever mirrored: a controller on
// the same network never sees this robot's commands.
//
// Threads: the stack thread alone handles the stack's LCM (the controller's comms side runs
// there, as in rt_controller's lockstep loop); the host thread alone handles the RobotEnv's.
// Each forwards by publishing onto the other's LCM, which LCM synchronises.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "mtrf/robot_description/description.hpp"
#include "mtrf/sim_bridge/mocap_emulator.hpp"

namespace mtrf::sim_robot {

struct InProcessConfig {
  std::string scene_path;   // MJCF scene of the family (models/scenes/*.xml)
  uint32_t seed = 1;        // sim_bridge --seed: mocap noise, fault-injection streams
  sim::MocapConfig mocap;   // sim_bridge's mocap options
  std::string faults_path;  // sim_bridge --faults ("": none)
  // The UDP LCM the telemetry is mirrored onto ("": LCM_DEFAULT_URL or LCM's default);
  // mirror = false publishes nothing outside the process (benchmarks).
  std::string mirror_url;
  bool mirror = true;
  int action_timeout_ms = 1000;  // rt_controller's lockstep wait for the host's action
};

class InProcessRobot {
 public:
  // Starts the stack thread. `host_lcm`: the RobotEnv's LCM, opened on "memq://"; it must
  // outlive this object. Throws std::runtime_error on a configuration the controller refuses
  // (rt_controller --check-config), a scene that does not load or an LCM that does not open.
  InProcessRobot(robot::Description d, lcm::LCM& host_lcm, InProcessConfig config);
  // Stops the stack thread (at most one action_timeout_ms), disables every motor and says on
  // stderr how the run went (cycles, set_state used, the controller's mode and faults).
  ~InProcessRobot();
  InProcessRobot(const InProcessRobot&) = delete;
  InProcessRobot& operator=(const InProcessRobot&) = delete;

  // False once the stack thread ended by itself (physics diverged, the controller shut down);
  // the host then sees a silent robot.
  bool running() const { return !finished_.load(); }

 private:
  struct Stack;
  void run_stack();
  void to_host(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void to_stack(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void to_mirror(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  robot::Description d_;
  InProcessConfig config_;
  lcm::LCM* host_lcm_;
  lcm::LCM stack_lcm_{"memq://"};
  std::unique_ptr<lcm::LCM> mirror_lcm_;
  std::unique_ptr<Stack> stack_;
  std::vector<lcm::Subscription*> host_side_subscriptions_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace mtrf::sim_robot
