#include "mtrf/msg/training_stats.hpp"

#include <limits>

#include "checker.hpp"

namespace mtrf::msg {

using wire::Field;
using wire::Kind;

training_stats_t make_training_stats(const std::vector<std::string>& task_names) {
  training_stats_t m{};
  m.current_task = 0;
  const auto n = task_names.size();
  m.n_tasks = static_cast<int32_t>(n);
  m.task_name = task_names;
  m.successes.assign(n, 0);
  m.attempts.assign(n, 0);
  m.buffer_size.assign(n, 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  m.critic_loss.assign(n, nan);
  m.actor_loss.assign(n, nan);
  m.alpha.assign(n, 1.0F);
  return m;
}

Verdict validate(const training_stats_t& m, const Layout& /*layout*/) {
  detail::Checker c("training_stats_t");
  c.at_least("utime", m.utime, int64_t{0});
  c.at_least("seq", m.seq, int64_t{0});
  c.at_least("session_id", m.session_id, int64_t{0});
  c.at_least("env_step", m.env_step, int64_t{0});
  c.finite("steps_per_s", m.steps_per_s);
  c.at_least("steps_per_s", m.steps_per_s, 0.0);
  c.at_least("resets_used", m.resets_used, int64_t{0});
  c.at_least("n_tasks", m.n_tasks, int64_t{1});
  if (m.current_task < 0 || m.current_task >= m.n_tasks) {
    c.fail("current_task", std::to_string(m.current_task),
           "must be a task index below n_tasks = " + std::to_string(m.n_tasks));
  }
  c.vector_size("task_name", m.task_name.size(), m.n_tasks, "n_tasks");
  c.vector_size("successes", m.successes.size(), m.n_tasks, "n_tasks");
  c.vector_size("attempts", m.attempts.size(), m.n_tasks, "n_tasks");
  c.vector_size("buffer_size", m.buffer_size.size(), m.n_tasks, "n_tasks");
  c.vector_size("critic_loss", m.critic_loss.size(), m.n_tasks, "n_tasks");
  c.vector_size("actor_loss", m.actor_loss.size(), m.n_tasks, "n_tasks");
  c.vector_size("alpha", m.alpha.size(), m.n_tasks, "n_tasks");
  for (std::size_t t = 0; t < m.task_name.size() && !c.failed(); ++t) {
    const std::string at = detail::Checker::indexed("", t);
    if (m.task_name[t].empty())
      c.fail(std::string("task_name").append(at), "''", "must not be empty");
    if (t < m.successes.size() && t < m.attempts.size()) {
      c.at_least((std::string("successes").append(at)).c_str(), m.successes[t], int64_t{0});
      if (m.successes[t] > m.attempts[t]) {
        c.fail(std::string("successes").append(at), std::to_string(m.successes[t]),
               "must not exceed attempts" + at + " = " + std::to_string(m.attempts[t]));
      }
    }
    if (t < m.buffer_size.size())
      c.at_least((std::string("buffer_size").append(at)).c_str(), m.buffer_size[t], int64_t{0});
    // NaN means "not trained in this phase"; infinities are never meaningful.
    for (const auto* values : {&m.critic_loss, &m.actor_loss, &m.alpha}) {
      if (t < values->size() && std::isinf((*values)[t]))
        c.fail("loss/alpha" + at, "inf", "must not be infinite");
    }
  }
  return c.verdict();
}

template <>
const wire::Schema& schema_of<training_stats_t>() {
  static constexpr Field kFields[] = {
      {"utime", Kind::i64, 1, -1},        {"seq", Kind::i64, 1, -1},
      {"session_id", Kind::i64, 1, -1},   {"env_step", Kind::i64, 1, -1},
      {"current_task", Kind::i32, 1, -1}, {"steps_per_s", Kind::f64, 1, -1},
      {"resets_used", Kind::i64, 1, -1},  {"n_tasks", Kind::i32, 1, -1},
      {"task_name", Kind::string, 0, 7},  {"successes", Kind::i64, 0, 7},
      {"attempts", Kind::i64, 0, 7},      {"buffer_size", Kind::i64, 0, 7},
      {"critic_loss", Kind::f32, 0, 7},   {"actor_loss", Kind::f32, 0, 7},
      {"alpha", Kind::f32, 0, 7},
  };
  static const wire::Schema kSchema{"training_stats_t", training_stats_t::getHash(), kFields};
  return kSchema;
}

}  // namespace mtrf::msg
