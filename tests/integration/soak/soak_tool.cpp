// soak_tool: the C++ half of scripts/soak (docs/operations.md "Soak").
//
//   soak_tool plan    --robot R --seed S --seconds T --out faults.yaml
//   soak_tool judge   --robot R --plan faults.yaml --run-dir DIR --family F --minutes M ...
//                     [--lockstep]
//   soak_tool dump    --robot R --run-dir DIR --from-s A --to-s B [--lockstep]
//
// `plan` writes the random fault schedule sim_bridge --faults reads (fault_plan.hpp); the host
// resets the FAULTs it causes itself (host_learner train --fault-policy, soak/fault_policy.yaml).
// `judge` reads the run's LCM log and run folder and prints the soak summary JSON (judge.hpp);
// exit 0 only when the run passed. A lockstep run is judged on the sim clock (sim_time.hpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "fault_plan.hpp"
#include "judge.hpp"
#include "log_reader.hpp"
#include "sim_time.hpp"
#include "mtrf/host/run_folder.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/replay_buffer.hpp"

namespace fs = std::filesystem;
using namespace mtrf;

namespace {

// ---- judge -----------------------------------------------------------------------------------

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20)
      o += ' ';
    else
      o += c;
  }
  return o + "\"";
}

std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string json_codes(int64_t bits) {
  std::string o = "[";
  for (int code = 1; code < 64; ++code) {
    if (((bits >> code) & 1) == 0) continue;
    if (o.size() > 1) o += ", ";
    o += json_str(soak::code_names(int64_t{1} << code));
  }
  return o + "]";
}

// RUN_DIR/rss.txt: lines "start|end <process> <VmRSS kB>" written by scripts/soak.
std::map<std::string, std::map<std::string, long>> read_rss(const fs::path& path) {
  std::map<std::string, std::map<std::string, long>> out;
  std::ifstream in(path);
  std::string when, name;
  long kb = 0;
  while (in >> when >> name >> kb) out[when][name] = kb;
  return out;
}

std::string json_rss(const std::map<std::string, long>& m) {
  std::string o = "{";
  for (const char* p : {"sim_bridge", "rt_controller", "host_learner"}) {
    if (o.size() > 1) o += ", ";
    const auto it = m.find(p);
    o += json_str(p) + ": " + (it == m.end() ? std::string("null") : std::to_string(it->second));
  }
  return o + "}";
}

int64_t max_resets_used(const fs::path& metrics) {
  std::ifstream in(metrics);
  const std::regex re("\"resets_used\": ([0-9]+)");
  int64_t worst = 0;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) worst = std::max<int64_t>(worst, std::stoll(m[1]));
  }
  return worst;
}

// The newest "N set_state used" of sim_bridge's exit line (-1: none).
int64_t set_state_used(const fs::path& log) {
  std::ifstream in(log);
  const std::regex re("([0-9]+) set_state used");
  int64_t n = -1;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) n = std::stoll(m[1]);
  }
  return n;
}

struct JudgeArgs {
  std::string plan, run_dir, family;
  double minutes = 0, wall_s = 0;
  int64_t host_restarts = 0, seed = 0;
  bool lockstep = false;
  std::string out;
};

// The run's LCM log (lcm.log.00, .01, ... in order) as a timeline; a lockstep run's on the sim
// clock (sim_time.hpp).
soak::Timeline read_timeline(const robot::Description& d, const fs::path& run, bool lockstep,
                             soak::LogStats* stats = nullptr) {
  std::vector<std::string> logs;
  for (const auto& e : fs::directory_iterator(run))
    if (e.path().filename().string().rfind("lcm.log", 0) == 0) logs.push_back(e.path().string());
  std::sort(logs.begin(), logs.end());
  if (logs.empty()) throw std::runtime_error("no lcm.log.* in " + run.string());
  soak::Timeline t;
  const soak::LogStats s = soak::read_logs(logs, d, d.id, t);
  if (stats != nullptr) *stats = s;
  if (lockstep) soak::lockstep_to_sim_time(t, 1.0 / d.rates.control_hz);
  return t;
}

int judge(const robot::Description& d, const JudgeArgs& a) {
  const fs::path run(a.run_dir);
  const std::vector<soak::PlannedFault> plan = soak::load_plan(a.plan);
  soak::LogStats log_stats;
  const soak::Timeline timeline = read_timeline(d, run, a.lockstep, &log_stats);
  const soak::Judgement j = soak::judge(plan, d, timeline);

  // Committed transitions: the host's count at its newest checkpoint (written at every stop);
  // present: what the replay files hold now.
  int64_t committed = -1, in_replay = 0;
  host::RunFolder folder(run);
  if (const auto latest = folder.latest_checkpoint())
    committed = host::RunFolder::load_state(*latest).learned_transitions;
  const YAML::Node config = YAML::LoadFile((run / "config.json").string());
  for (const auto& slot : config["slots"]) {
    const fs::path p = run / (slot.as<std::string>() + ".replay");
    if (!fs::exists(p)) continue;
    // Dimensions and capacity from the file's own header (docs/sac.md §3), then opened and
    // validated (magic, version, CRC, size) by the replay buffer itself.
    std::ifstream in(p, std::ios::binary);
    unsigned char h[32] = {};
    in.read(reinterpret_cast<char*>(h), sizeof h);
    auto u32 = [&](int at) {
      return static_cast<uint32_t>(h[at] | h[at + 1] << 8 | h[at + 2] << 16 |
                                   static_cast<uint32_t>(h[at + 3]) << 24);
    };
    const uint64_t capacity = u32(24) | static_cast<uint64_t>(u32(28)) << 32;
    in_replay +=
        sac::ReplayBuffer::open_file(p.string(), static_cast<int>(u32(16)),
                                     static_cast<int>(u32(20)), static_cast<int64_t>(capacity))
            .size();
  }
  const int64_t lost = committed < 0 ? -1 : std::max<int64_t>(0, committed - in_replay);
  const int64_t resets = max_resets_used(run / "metrics.jsonl");
  const int64_t set_states = set_state_used(run / "sim_bridge.log");
  const auto rss = read_rss(run / "rss.txt");

  const int64_t t_origin = timeline.sim_clock.empty()
                               ? (timeline.status.empty() ? 0 : timeline.status.front().utime)
                               : timeline.sim_clock.front().utime -
                                     static_cast<int64_t>(timeline.sim_clock.front().sim_s * 1e6);
  int injected = 0;
  bool all_ok = true;
  std::string faults = "[";
  for (const soak::FaultVerdict& v : j.faults) {
    if (v.injected_utime) ++injected;
    all_ok = all_ok && v.ok;
    if (faults.size() > 1) faults += ",";
    faults +=
        "\n    {\"kind\": " + json_str(v.fault.kind) + ", \"target\": " + json_str(v.fault.target) +
        ", \"value\": " + json_num(v.fault.value) +
        ", \"duration_s\": " + json_num(v.fault.duration_s) +
        ", \"time_s\": " + json_num(v.fault.at_s) + ", \"expected\": " + json_str(v.expected.text) +
        ", \"expected_codes\": " + json_codes(static_cast<int64_t>(v.expected.codes)) +
        ", \"deadline_ms\": " + json_num(v.expected.deadline_ms) +
        ", \"judged_within_ms\": " + json_num(v.judged_within_ms) +
        ", \"observed\": " + json_str(v.observed) +
        ", \"reaction_ms\": " + json_num(v.reaction_ms) +
        ", \"reaction_ms_at_least\": " + json_num(v.reaction_ms_at_least) +
        ", \"masked\": " + (v.masked ? "true" : "false") +
        ", \"recovered\": " + (v.recovered ? "true" : "false") +
        ", \"recovery_s\": " + json_num(v.recovery_s) + ", \"ok\": " + (v.ok ? "true" : "false") +
        "}";
  }
  faults += "]";
  std::string unplanned = "[";
  for (const soak::UnplannedFault& u : j.unplanned) {
    if (unplanned.size() > 1) unplanned += ",";
    unplanned += "\n    {\"time_s\": " + json_num(static_cast<double>(u.utime - t_origin) / 1e6) +
                 ", \"codes\": " + json_codes(u.codes) +
                 ", \"codes_latched\": " + json_codes(u.codes_latched) +
                 ", \"recovered\": " + (u.recovered ? "true" : "false") +
                 ", \"recovery_s\": " + json_num(u.recovery_s) +
                 ", \"sim_late_ms\": " + json_num(u.sim_late_ms) +
                 ", \"stall\": " + (u.stall ? "true" : "false") +
                 ", \"ok\": " + (u.ok ? "true" : "false") + "}";
  }
  unplanned += "]";
  std::string violations = "[";
  for (std::size_t i = 0; i < j.violations.size() && i < 10; ++i) {
    const soak::LimitExcess& x = j.violations[i];
    if (violations.size() > 1) violations += ",";
    violations += "\n    {\"time_s\": " + json_num(static_cast<double>(x.utime - t_origin) / 1e6) +
                  ", \"joint\": " + json_str(d.joints[static_cast<std::size_t>(x.joint)].name) +
                  ", \"quantity\": " + json_str(x.quantity) +
                  ", \"measured\": " + json_num(x.measured) + ", \"limit\": " + json_num(x.limit) +
                  "}";
  }
  violations += "]";

  std::vector<std::string> failures;
  if (!j.violations.empty())
    failures.push_back(std::to_string(j.violations.size()) + " safety-limit violations");
  if (lost != 0)
    failures.push_back(lost < 0 ? "no checkpoint: committed transitions unknown"
                                : std::to_string(lost) + " committed transitions lost");
  if (!all_ok) failures.push_back("an injected fault's reaction or recovery was wrong");
  if (const auto stuck = std::count_if(j.unplanned.begin(), j.unplanned.end(),
                                       [](const soak::UnplannedFault& u) { return !u.ok; });
      stuck != 0) {
    failures.push_back(std::to_string(stuck) + " unplanned FAULTs not back in RUNNING within " +
                       json_num(soak::JudgeOptions{}.recovery_deadline_s) + " s");
  }
  if (resets != 0) failures.push_back("resets_used = " + std::to_string(resets));
  if (injected == 0) failures.push_back("no fault was injected");
  if (timeline.states == 0) failures.push_back("no STATE in the log: nothing was judged");
  std::string failure_list = "[";
  for (const auto& f : failures)
    failure_list += (failure_list.size() > 1 ? ", " : "") + json_str(f);
  failure_list += "]";

  std::ostringstream o;
  o << "{\"minutes\": " << json_num(a.minutes) << ", \"wall_s\": " << json_num(a.wall_s)
    << ", \"family\": " << json_str(a.family) << ", \"robot\": " << json_str(d.id)
    << ", \"seed\": " << a.seed << ",\n  \"cycles\": " << j.cycles
    << ", \"overruns\": " << j.overruns << ", \"skipped_periods\": " << j.skipped_periods
    << ", \"controller_restarts\": " << j.controller_restarts
    << ", \"host_restarts\": " << a.host_restarts << ", \"sessions\": " << j.sessions
    << ", \"holds\": " << j.holds << ",\n  \"faults_injected\": " << injected << ", \"faults_ok\": "
    << std::count_if(j.faults.begin(), j.faults.end(), [](const auto& v) { return v.ok; })
    << ", \"faults\": " << faults << ",\n  \"unplanned_faults\": " << unplanned
    << ",\n  \"violations\": " << j.violations.size() << ", \"violation_examples\": " << violations
    << ", \"excused_readings\": " << j.excused_readings
    << ", \"states_checked\": " << timeline.states
    << ",\n  \"transitions_committed\": " << committed << ", \"replay_transitions\": " << in_replay
    << ", \"lost_transitions\": " << lost << ", \"resets_used\": " << resets
    << ", \"set_state_used\": " << set_states << ",\n  \"rss_kb_start\": "
    << json_rss(rss.count("start") ? rss.at("start") : std::map<std::string, long>{})
    << ", \"rss_kb_end\": "
    << json_rss(rss.count("end") ? rss.at("end") : std::map<std::string, long>{})
    << ",\n  \"log_events\": " << log_stats.events
    << ", \"log_undecodable\": " << log_stats.undecodable
    << ",\n  \"ok\": " << (failures.empty() ? "true" : "false")
    << ", \"failures\": " << failure_list << "}\n";
  const std::string text = o.str();
  std::fputs(text.c_str(), stdout);
  if (!a.out.empty()) {
    std::ofstream(a.out) << text;
  }
  return failures.empty() ? 0 : 1;
}

// Every CTRL_STATUS and OBS between two sim times, one line each, for reading a failed verdict.
int dump(const robot::Description& d, const std::string& run_dir, double from_s, double to_s,
         bool lockstep) {
  const soak::Timeline t = read_timeline(d, run_dir, lockstep);
  const auto from = soak::wall_time_of(t.sim_clock, from_s);
  const auto to = soak::wall_time_of(t.sim_clock, to_s);
  if (!from) {
    std::fprintf(stderr, "soak_tool dump: the run never reached sim time %.3f s\n", from_s);
    return 1;
  }
  const int64_t end = to.value_or(INT64_MAX);
  for (const auto& s : t.status) {
    if (s.utime < *from || s.utime > end) continue;
    std::printf("%10.3f STATUS mode %d session %lld cycles %lld overruns %lld faults %s\n",
                from_s + static_cast<double>(s.utime - *from) / 1e6, s.mode,
                static_cast<long long>(s.session_id), static_cast<long long>(s.cycles),
                static_cast<long long>(s.overruns), soak::code_names(s.fault_bits).c_str());
  }
  for (const auto& o : t.obs) {
    if (o.utime < *from || o.utime > end) continue;
    std::printf("%10.3f OBS object_valid %d\n", from_s + static_cast<double>(o.utime - *from) / 1e6,
                o.object_valid ? 1 : 0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soak_tool: the fault plan and the judging of scripts/soak"};
  app.require_subcommand(1);
  std::string robot_path, robot_id;
  app.add_option("--robot", robot_path, "robot description YAML")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--robot-id", robot_id, "robot id (default: the description's)");

  CLI::App* p = app.add_subcommand("plan", "write a random fault schedule (sim_bridge --faults)");
  std::uint64_t seed = 1;
  soak::PlanOptions po;
  std::string out;
  p->add_option("--seed", seed)->required();
  p->add_option("--seconds", po.run_s, "length of the run [s]")->required();
  p->add_option("--first-s", po.first_s)->capture_default_str();
  p->add_option("--spacing-s", po.spacing_s)->capture_default_str();
  p->add_option("--jitter-s", po.jitter_s)->capture_default_str();
  p->add_option("--tail-s", po.tail_s)->capture_default_str();
  p->add_option("--out", out, "schedule YAML to write")->required();

  CLI::App* jc = app.add_subcommand("judge", "judge a finished soak run; prints the summary JSON");
  JudgeArgs ja;
  jc->add_option("--plan", ja.plan)->required()->check(CLI::ExistingFile);
  jc->add_option("--run-dir", ja.run_dir)->required()->check(CLI::ExistingDirectory);
  jc->add_option("--family", ja.family)->required();
  jc->add_option("--minutes", ja.minutes)->required();
  jc->add_option("--wall-s", ja.wall_s, "wall seconds the run lasted");
  jc->add_option("--seed", ja.seed);
  jc->add_option("--host-restarts", ja.host_restarts);
  jc->add_option("--out", ja.out, "also write the JSON here");
  jc->add_flag("--lockstep", ja.lockstep, "a lockstep run: judged on the sim clock");
  CLI::App* dc = app.add_subcommand("dump", "print CTRL_STATUS and OBS between two sim times");
  std::string dump_dir;
  double dump_from = 0, dump_to = 0;
  bool dump_lockstep = false;
  dc->add_option("--run-dir", dump_dir)->required()->check(CLI::ExistingDirectory);
  dc->add_option("--from-s", dump_from, "sim time [s]")->required();
  dc->add_option("--to-s", dump_to, "sim time [s]")->required();
  dc->add_flag("--lockstep", dump_lockstep, "a lockstep run: times on the sim clock");
  CLI11_PARSE(app, argc, argv);

  try {
    robot::Description d = robot::load_description(robot_path);
    if (!robot_id.empty()) d = robot::with_id(d, robot_id);
    if (p->parsed()) {
      const auto plan = soak::random_plan(d, seed, po);
      std::ofstream(out) << soak::to_yaml(plan);
      std::fprintf(stderr, "soak_tool plan: %zu faults in %s\n", plan.size(), out.c_str());
      return plan.empty() ? 1 : 0;
    }
    if (dc->parsed()) return dump(d, dump_dir, dump_from, dump_to, dump_lockstep);
    return judge(d, ja);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soak_tool: %s\n", e.what());
    return 1;
  }
}
