#include "mtrf/sim_bridge/fault_schedule.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "mtrf/msg/sim_command.hpp"

namespace mtrf::sim {
namespace {

using S = sim_command_t;

constexpr std::array<std::pair<const char*, int8_t>, 10> kFaults{
    {{"all", S::FAULT_ALL},
     {"frame_drop", S::FAULT_FRAME_DROP},
     {"frame_delay", S::FAULT_FRAME_DELAY},
     {"frame_corrupt", S::FAULT_FRAME_CORRUPT},
     {"bus_off", S::FAULT_BUS_OFF},
     {"motor_fault", S::FAULT_MOTOR_FAULT},
     {"encoder_spike", S::FAULT_ENCODER_SPIKE},
     {"mocap_dropout", S::FAULT_MOCAP_DROPOUT},
     {"estop", S::FAULT_ESTOP},
     {"object_push", S::FAULT_OBJECT_PUSH}}};

bool fault_code(const std::string& name, int8_t& out) {
  for (const auto& [n, code] : kFaults) {
    if (name == n) {
      out = code;
      return true;
    }
  }
  return false;
}

}  // namespace

FaultSchedule FaultSchedule::from_string(const std::string& yaml, const std::string& source) {
  std::vector<std::string> errors;
  FaultSchedule schedule;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(source + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
  const YAML::Node faults = root["faults"];
  if (!faults || !faults.IsSequence())
    throw std::runtime_error(source + ": faults: missing (a list of entries)");
  msg::Layout unchecked;  // sizes of set_state are not used here
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const YAML::Node e = faults[i];
    const std::string at = source + ": faults[" + std::to_string(i) + "]";
    auto fail = [&](const std::string& key, const std::string& value, const std::string& rule) {
      errors.push_back(at + "." + key + " = " + value + ": " + rule);
    };
    ScheduledCommand c;
    c.command = msg::make_sim_command(S::VERB_INJECT_FAULT);
    try {
      if (!e["at_s"]) {
        fail("at_s", "(missing)", "needs the sim time in s");
        continue;
      }
      c.at_s = e["at_s"].as<double>();
      if (!(c.at_s >= 0)) fail("at_s", e["at_s"].Scalar(), "must be >= 0");
      const bool clear = static_cast<bool>(e["clear"]);
      const std::string key = clear ? "clear" : "fault";
      if (!e[key]) {
        fail("fault", "(missing)", "needs 'fault: <name>' or 'clear: <name>'");
        continue;
      }
      const std::string name = e[key].as<std::string>();
      if (!fault_code(name, c.command.fault)) {
        fail(key, name,
             "unknown fault (frame_drop, frame_delay, frame_corrupt, bus_off, motor_fault, "
             "encoder_spike, mocap_dropout, estop, object_push, all)");
        continue;
      }
      if (clear) c.command.verb = S::VERB_CLEAR_FAULT;
      if (e["target"]) c.command.target = e["target"].as<std::string>();
      if (e["value"]) c.command.value = e["value"].as<double>();
      if (e["duration_s"]) c.command.duration_s = e["duration_s"].as<double>();
      for (auto it = e.begin(); it != e.end(); ++it) {
        const std::string k = it->first.as<std::string>();
        if (k != "at_s" && k != "fault" && k != "clear" && k != "target" && k != "value" &&
            k != "duration_s") {
          fail(k, it->second.IsScalar() ? it->second.Scalar() : "...", "unknown key");
        }
      }
    } catch (const YAML::Exception& ex) {
      fail("(entry)", "...", std::string("wrong type: ") + ex.what());
      continue;
    }
    if (msg::Verdict v = msg::validate(c.command, unchecked); !v) {
      errors.push_back(at + ": " + v.reason());
      continue;
    }
    schedule.entries_.push_back(c);
  }
  if (!errors.empty()) {
    std::string all;
    for (const auto& line : errors) all += (all.empty() ? "" : "\n") + line;
    throw std::runtime_error(all);
  }
  std::stable_sort(
      schedule.entries_.begin(), schedule.entries_.end(),
      [](const ScheduledCommand& a, const ScheduledCommand& b) { return a.at_s < b.at_s; });
  return schedule;
}

FaultSchedule FaultSchedule::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the fault schedule");
  std::ostringstream text;
  text << in.rdbuf();
  return from_string(text.str(), path);
}

const sim_command_t* FaultSchedule::due(double now_s) {
  if (next_ >= entries_.size() || entries_[next_].at_s > now_s) return nullptr;
  return &entries_[next_++].command;
}

}  // namespace mtrf::sim
