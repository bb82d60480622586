#pragma once
// The simulated robot, one control period at a time: the virtual motor firmware on the sim ends
// of the buses, the MuJoCo scene, mocap and the sim commands (docs/sim_bridge.md). sim_bridge's
// process loop and the in-process robot (sim_robot/) both step this one class, so the two run
// the same physics, firmware and fault injection in the same order.
//
// Per period, step(): scheduled faults due, timed faults expired, the firmware reads the
// controller's command frames, MuJoCo steps (or holds while paused), the firmware answers with
// reply frames; the motor watchdog's trips are reported on stderr as they happen; MOCAP at the
// mocap rate and SIM_STATE (the whole MuJoCo state) at the policy rate go out on `lcm`.
// SIM_COMMAND is subscribed on `lcm` and applied when that LCM is handled (by whoever owns it).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "mtrf/hw/bus.hpp"
#include "mtrf/hw/layout.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/robot_description/description.hpp"
#include "mtrf/sim_bridge/fault_schedule.hpp"
#include "mtrf/sim_bridge/faulty_bus.hpp"
#include "mtrf/sim_bridge/mocap_bodies.hpp"
#include "mtrf/sim_bridge/sim_commands.hpp"
#include "mtrf/sim_bridge/simulation.hpp"
#include "mtrf/sim_bridge/virtual_firmware.hpp"

namespace mtrf::sim {

struct PlantConfig {
  uint32_t seed = 1;  // mocap noise and the fault-injecting buses' random streams
  MocapConfig mocap;
  std::string faults_path;  // fault schedule YAML ("": none)
};

class Plant {
 public:
  // `buses`: the sim ends, in the order of the description's buses; they must outlive the
  // plant, as must `lcm` and `d`. Throws on a scene or fault schedule that does not load.
  Plant(const robot::Description& d, const hw::Layout& layout, const std::string& scene_path,
        const std::vector<hw::Bus*>& buses, const PlantConfig& config, lcm::LCM& lcm);
  ~Plant();  // unsubscribes from `lcm`, which may live on
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // One control period. `worst_late_s`: realtime only, the latest any period started since the
  // last SIM_STATE (sent in its duration_s). True when this period published a SIM_STATE.
  // Throws std::runtime_error when the physics diverges (NaN).
  bool step(double worst_late_s = 0);

  // The fault-injecting buses the firmware talks through (lockstep: wait on these).
  const std::vector<FaultyBus*>& buses() const { return faulty_ptrs_; }
  int64_t cycles() const { return cycle_; }
  // How the run went, one line (sim_bridge's last words).
  std::string summary() const;
  Simulation& simulation() { return sim_; }

 private:
  void on_sim_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void report_motor_timeouts();

  const robot::Description* d_;
  lcm::LCM* lcm_;
  lcm::Subscription* sim_command_subscription_ = nullptr;
  std::vector<std::unique_ptr<FaultyBus>> faulty_;
  std::vector<FaultyBus*> faulty_ptrs_;
  std::vector<hw::Bus*> firmware_buses_;
  Simulation sim_;
  VirtualFirmware firmware_;
  SimCommands commands_;
  FaultSchedule schedule_;
  MocapBodies mocap_;
  msg::Layout message_layout_;
  std::string mocap_channel_, sim_state_channel_;
  double period_s_;
  int mocap_every_, sim_state_every_;
  int64_t cycle_ = 0;
  int64_t sim_state_seq_ = 0;
  int64_t refused_commands_ = 0;
  std::vector<uint8_t> timeout_reported_;
};

}  // namespace mtrf::sim
