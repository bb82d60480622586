// SAC update throughput and batch-1 policy inference latency of the C++ engine.
//
// For each (hidden, batch) configuration and thread count it prints one JSON line:
//   {"engine":"mtrf_sac","obs":60,"act":22,"hidden":256,"batch":256,"threads":1,
//    "updates_per_s":...,"inference_us":...}
// An update is SacAgent::update() on a fixed random minibatch (critics, actor, temperature and
// Polyak targets; replay sampling excluded, as in the PyTorch twin compare_pytorch.py).
// inference_us is the median latency of PolicySnapshot::act (stochastic) on one observation.
// Default: about 2 s of updates per configuration; --seconds sets it (--long = 10 s).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mtrf/sac/policy_snapshot.hpp"
#include "mtrf/sac/sac_agent.hpp"
#include "mtrf/sac/threads.hpp"

namespace {

using mtrf::sac::ActMode;
using mtrf::sac::PolicySnapshot;
using mtrf::sac::Rng;
using mtrf::sac::SacAgent;
using mtrf::sac::SacConfig;
using mtrf::sac::TransitionBatch;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TransitionBatch random_batch(int obs_dim, int act_dim, int batch, Rng& rng) {
  TransitionBatch b;
  b.resize(obs_dim, act_dim, batch);
  for (auto* m : {&b.obs, &b.next_obs, &b.action}) {
    for (Eigen::Index k = 0; k < m->size(); ++k) (*m)(k) = rng.uniform(-1.0f, 1.0f);
  }
  for (int i = 0; i < batch; ++i) b.reward(i) = rng.uniform(-1.0f, 0.0f);
  b.done.setZero();
  return b;
}

double updates_per_second(SacAgent& agent, const TransitionBatch& batch, double seconds) {
  for (int i = 0; i < 3; ++i) agent.update(batch);  // warm-up: workspaces, caches, OpenMP pool
  long updates = 0;
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  do {
    agent.update(batch);
    ++updates;
    elapsed = seconds_since(t0);
  } while (elapsed < seconds || updates < 5);
  return static_cast<double>(updates) / elapsed;
}

double median_inference_us(PolicySnapshot& snapshot, int obs_dim, int act_dim) {
  std::vector<float> obs(static_cast<std::size_t>(obs_dim), 0.1f),
      action(static_cast<std::size_t>(act_dim));
  for (int i = 0; i < 200; ++i) snapshot.act_rt(obs, action, ActMode::kSample);
  constexpr int kRounds = 51, kCallsPerRound = 200;
  std::vector<double> per_call_us;
  for (int r = 0; r < kRounds; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kCallsPerRound; ++i) {
      obs[0] = static_cast<float>(i) * 1e-3f;  // a changing input, so nothing is hoisted
      snapshot.act_rt(obs, action, ActMode::kSample);
    }
    per_call_us.push_back(seconds_since(t0) * 1e6 / kCallsPerRound);
  }
  std::nth_element(per_call_us.begin(), per_call_us.begin() + kRounds / 2, per_call_us.end());
  return per_call_us[kRounds / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SAC update and inference benchmark of mtrf::sac (JSON lines on stdout)"};
  double seconds = 2.0;
  bool long_run = false;
  int obs_dim = 60, act_dim = 22;
  std::vector<int> threads{1, 2};
  std::vector<std::string> configs{"256x256/256", "512x512/1024"};
  app.add_option("--seconds", seconds, "update timing per configuration, s")
      ->check(CLI::PositiveNumber);
  app.add_flag("--long", long_run, "10 s per configuration");
  app.add_option("--obs", obs_dim, "observation size")->check(CLI::PositiveNumber);
  app.add_option("--act", act_dim, "action size")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "thread counts to run")->check(CLI::PositiveNumber);
  app.add_option("--configs", configs, "HIDDEN[xHIDDEN...]/BATCH entries");
  CLI11_PARSE(app, argc, argv);
  if (long_run) seconds = 10.0;

  for (const auto& spec : configs) {
    const auto slash = spec.find('/');
    if (slash == std::string::npos) {
      std::fprintf(stderr, "--configs entry '%s': expected HIDDENxHIDDEN/BATCH\n", spec.c_str());
      return 2;
    }
    std::vector<int> hidden;
    std::size_t at = 0;
    const std::string widths = spec.substr(0, slash);
    while (at < widths.size()) {
      const auto x = widths.find('x', at);
      hidden.push_back(std::stoi(widths.substr(at, x - at)));
      at = (x == std::string::npos) ? widths.size() : x + 1;
    }
    const int batch = std::stoi(spec.substr(slash + 1));
    for (int t : threads) {
      const int in_effect = mtrf::sac::set_num_threads(t);
      SacConfig c = SacConfig::released_mtrf(obs_dim, act_dim);
      c.hidden = hidden;
      c.batch_size = batch;
      c.seed = 1;
      SacAgent agent(c);
      Rng rng(2);
      const auto b = random_batch(obs_dim, act_dim, batch, rng);
      const double ups = updates_per_second(agent, b, seconds);
      PolicySnapshot snapshot(agent.actor(), c.log_std, 3);
      const double inference_us = median_inference_us(snapshot, obs_dim, act_dim);
      std::printf(
          "{\"engine\":\"mtrf_sac\",\"obs\":%d,\"act\":%d,\"hidden\":%d,\"layers\":%zu,\"batch\":%"
          "d,"
          "\"threads\":%d,\"updates_per_s\":%.2f,\"inference_us\":%.2f}\n",
          obs_dim, act_dim, hidden.front(), hidden.size(), batch, in_effect, ups, inference_us);
      std::fflush(stdout);
    }
  }
  return 0;
}
