#include "mtrf/host/run_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace mtrf::host {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string json_string(const std::string& s) {
  return "\"" + s + "\"";
}

}  // namespace

RunMetrics::RunMetrics(const std::string& path, std::vector<std::string> slot_names, int window,
                       std::int64_t target_steps, std::int64_t start_steps)
    : out_(path, std::ios::app),
      path_(path),
      names_(std::move(slot_names)),
      window_(window),
      target_(target_steps),
      start_steps_(start_steps),
      recent_(names_.size()),
      since_summary_(names_.size(), 0),
      last_summary_step_(start_steps) {
  if (!out_) throw std::runtime_error("cannot append to '" + path + "'");
}

void RunMetrics::line(const std::string& json) {
  out_ << json << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "' (disk full?)");
}

void RunMetrics::phase(const PhaseRecord& p, std::int64_t resets_used) {
  auto& r = recent_[static_cast<std::size_t>(p.slot)];
  r.push_back(p.success);
  while (static_cast<int>(r.size()) > window_) r.pop_front();
  ++since_summary_[static_cast<std::size_t>(p.slot)];
  std::ostringstream o;
  o << "{\"type\": \"phase\", \"robot\": " << json_string(p.robot)
    << ", \"env_step\": " << p.env_step << ", \"phase\": " << p.phase
    << ", \"task\": " << json_string(names_[static_cast<std::size_t>(p.slot)])
    << ", \"task_id\": " << p.slot << ", \"prev_task\": " << json_string(p.prev_task)
    << ", \"return\": " << number(p.ret) << ", \"success\": " << (p.success ? "true" : "false")
    << ", \"steps\": " << p.steps << ", \"aborted\": " << (p.aborted ? "true" : "false")
    << ", \"resets_used\": " << resets_used << "}";
  line(o.str());
}

double RunMetrics::success_rate(int slot) const {
  const auto& r = recent_[static_cast<std::size_t>(slot)];
  if (r.empty()) return NAN;
  int n = 0;
  for (bool b : r) n += b ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(r.size());
}

void RunMetrics::summary(const RunState& s, const std::vector<std::int64_t>& buffer_sizes,
                         const LinkCounts& link, std::int64_t resumes, const StepTimeSplit& split,
                         const std::vector<double>& alphas) {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_summary_time_).count();
  const double rate = dt > 0 ? static_cast<double>(s.env_steps - last_summary_step_) / dt : 0;
  std::int64_t phases = 0;
  for (auto n : since_summary_) phases += n;
  std::ostringstream o;
  o << "{\"type\": \"summary\", \"env_step\": " << s.env_steps
    << ", \"elapsed_s\": " << number(std::chrono::duration<double>(now - start_).count())
    << ", \"steps_per_s\": " << number(rate)
    << ", \"step_ms\": {\"robot\": " << number(split.robot_ms)
    << ", \"update\": " << number(split.update_ms) << ", \"other\": " << number(split.other_ms)
    << "}, \"updates_per_step\": " << number(split.updates_per_step)
    << ", \"checkpoint_ms\": " << number(split.checkpoint_ms)
    << ", \"eval_s\": " << number(split.eval_s) << ", \"resets_used\": " << s.resets_used
    << ", \"reconnects\": " << s.reconnects << ", \"learned\": " << s.learned_transitions
    << ", \"skipped\": " << s.skipped_transitions
    << ", \"link\": {\"observations_missed\": " << link.observations_missed
    << ", \"observation_duplicates\": " << link.observation_duplicates
    << ", \"actions_not_applied\": " << link.actions_not_applied << ", \"resumes\": " << resumes
    << "}, \"tasks\": [";
  for (std::size_t i = 0; i < names_.size(); ++i) o << (i ? ", " : "") << json_string(names_[i]);
  o << "], \"success_rate\": {";
  for (std::size_t i = 0; i < names_.size(); ++i)
    o << (i ? ", " : "") << json_string(names_[i]) << ": "
      << number(success_rate(static_cast<int>(i)));
  o << "}, \"task_frequency\": {";
  for (std::size_t i = 0; i < names_.size(); ++i) {
    o << (i ? ", " : "") << json_string(names_[i]) << ": "
      << number(phases > 0 ? static_cast<double>(since_summary_[i]) / static_cast<double>(phases)
                           : 0.0);
  }
  o << "}, \"buffer\": {";
  for (std::size_t i = 0; i < names_.size(); ++i)
    o << (i ? ", " : "") << json_string(names_[i]) << ": " << buffer_sizes[i];
  o << "}";
  if (!alphas.empty()) {
    if (alphas.size() != names_.size())
      throw std::invalid_argument("RunMetrics::summary: " + std::to_string(alphas.size()) +
                                  " temperatures for " + std::to_string(names_.size()) + " tasks");
    o << ", \"alpha\": {";
    for (std::size_t i = 0; i < names_.size(); ++i)
      o << (i ? ", " : "") << json_string(names_[i]) << ": " << number(alphas[i]);
    o << "}";
  }
  o << "}";
  line(o.str());
  last_summary_step_ = s.env_steps;
  last_summary_time_ = now;
  std::fill(since_summary_.begin(), since_summary_.end(), 0);
}

void RunMetrics::stopped(std::int64_t env_step, const std::string& reason) {
  std::string escaped;
  for (char c : reason) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c == '\n' ? ' ' : c;
  }
  line("{\"type\": \"stopped\", \"env_step\": " + std::to_string(env_step) +
       ", \"reason\": " + json_string(escaped) + "}");
}

void RunMetrics::progress(std::int64_t env_step, int current_slot) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(env_step - start_steps_) / elapsed : 0;
  const double eta = rate > 0 ? static_cast<double>(target_ - env_step) / rate : NAN;
  std::string tasks;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const double r = success_rate(static_cast<int>(i));
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %s", names_[i].c_str(),
                  std::isnan(r)
                      ? "-"
                      : std::to_string(static_cast<int>(std::lround(100 * r))).append("%").c_str());
    tasks += buf;
  }
  std::fprintf(
      stderr, "train: step %lld/%lld  %.1f steps/s  task %s  success (last %d):%s  ETA %s\n",
      static_cast<long long>(env_step), static_cast<long long>(target_), rate,
      names_[static_cast<std::size_t>(current_slot)].c_str(), window_, tasks.c_str(),
      std::isnan(eta) ? "-" : (std::to_string(static_cast<long long>(eta)) + " s").c_str());
}

}  // namespace mtrf::host
