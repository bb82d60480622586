// TaskGraph (declared edges, their validation), TaskFamily's task-name helpers and the action
// box map shared by every family (scale_to_box, relabel_action).
#include <algorithm>
#include <deque>

#include "mtrf/host/task_family.hpp"

namespace mtrf::host {
namespace {

std::string edge_list(const std::vector<std::string>& tasks,
                      const std::vector<std::pair<int, int>>& edges) {
  std::string out;
  for (const auto& [from, to] : edges) {
    if (!out.empty()) out += ", ";
    out += tasks[static_cast<std::size_t>(from)] + "->" + tasks[static_cast<std::size_t>(to)];
  }
  return out.empty() ? "none" : out;
}

}  // namespace

TaskGraph::TaskGraph(std::vector<std::string> tasks, std::vector<std::pair<int, int>> edges)
    : tasks_(std::move(tasks)), edges_(std::move(edges)) {
  if (tasks_.empty()) throw FamilyError("task graph: no tasks");
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    if (tasks_[i].empty()) throw FamilyError("task graph: task " + std::to_string(i) + " unnamed");
    for (std::size_t j = 0; j < i; ++j) {
      if (tasks_[i] == tasks_[j]) throw FamilyError("task graph: task '" + tasks_[i] + "' twice");
    }
  }
  const int n = static_cast<int>(tasks_.size());
  for (const auto& [from, to] : edges_) {
    if (from < 0 || from >= n || to < 0 || to >= n) {
      throw FamilyError("task graph: edge " + std::to_string(from) + "->" + std::to_string(to) +
                        " names a task outside 0.." + std::to_string(n - 1));
    }
  }
}

bool TaskGraph::has_edge(int from, int to) const {
  return std::find(edges_.begin(), edges_.end(), std::pair<int, int>{from, to}) != edges_.end();
}

void TaskGraph::validate(const std::string& family) const {
  const std::size_t n = tasks_.size();
  // The tasks each task reaches; the one reaching the fewest is the dead end to name.
  std::size_t worst = n;
  std::size_t worst_count = n;
  std::vector<bool> worst_seen;
  for (std::size_t start = 0; start < n; ++start) {
    std::vector<bool> seen(n, false);
    std::deque<int> open = {static_cast<int>(start)};
    seen[start] = true;
    while (!open.empty()) {
      const int at = open.front();
      open.pop_front();
      for (const auto& [from, to] : edges_) {
        if (from == at && !seen[static_cast<std::size_t>(to)]) {
          seen[static_cast<std::size_t>(to)] = true;
          open.push_back(to);
        }
      }
    }
    const auto count = static_cast<std::size_t>(std::count(seen.begin(), seen.end(), true));
    if (count < worst_count) {
      worst = start;
      worst_count = count;
      worst_seen = seen;
    }
  }
  if (worst == n) return;
  const auto goal = static_cast<std::size_t>(
      std::find(worst_seen.begin(), worst_seen.end(), false) - worst_seen.begin());
  throw FamilyError("family '" + family + "': task '" + tasks_[worst] + "' cannot reach '" +
                    tasks_[goal] +
                    "' through declared edges (declared: " + edge_list(tasks_, edges_) +
                    "); reset-free training needs every task reachable from every other");
}

void TaskGraph::check_transition(int from, int to) const {
  const int n = static_cast<int>(tasks_.size());
  if (to < 0 || to >= n) {
    throw FamilyError("task graph: selected task " + std::to_string(to) + " is outside 0.." +
                      std::to_string(n - 1));
  }
  if (from < 0) return;
  if (from >= n) {
    throw FamilyError("task graph: previous task " + std::to_string(from) + " is outside 0.." +
                      std::to_string(n - 1));
  }
  if (has_edge(from, to)) return;
  std::string successors;
  for (const auto& [f, t] : edges_) {
    if (f == from)
      successors += (successors.empty() ? "" : ", ") + tasks_[static_cast<std::size_t>(t)];
  }
  throw FamilyError("task graph: '" + tasks_[static_cast<std::size_t>(from)] + "' -> '" +
                    tasks_[static_cast<std::size_t>(to)] +
                    "' is not a declared edge (declared successors of '" +
                    tasks_[static_cast<std::size_t>(from)] +
                    "': " + (successors.empty() ? "none" : successors) + ")");
}

std::string TaskGraph::dot(const std::string& family) const {
  std::string out = "digraph \"" + family + "\" {\n";
  for (const std::string& t : tasks_) out += "  \"" + t + "\";\n";
  for (const auto& [from, to] : edges_) {
    out += "  \"" + tasks_[static_cast<std::size_t>(from)] + "\" -> \"" +
           tasks_[static_cast<std::size_t>(to)] + "\";\n";
  }
  return out + "}\n";
}

const std::string& TaskFamily::task_name(int task) const {
  if (task < 0 || task >= num_tasks()) {
    throw FamilyError("family '" + name_ + "': no task " + std::to_string(task) + " (it has " +
                      std::to_string(num_tasks()) + ")");
  }
  return graph_.tasks()[static_cast<std::size_t>(task)];
}

int TaskFamily::task_index(std::string_view name) const {
  const auto& tasks = graph_.tasks();
  const auto it = std::find(tasks.begin(), tasks.end(), name);
  if (it != tasks.end()) return static_cast<int>(it - tasks.begin());
  std::string known;
  for (const std::string& t : tasks) known += (known.empty() ? "" : ", ") + t;
  throw FamilyError("family '" + name_ + "': no task '" + std::string(name) + "' (tasks: " + known +
                    ")");
}

void scale_to_box(const ActionBox& box, std::span<const float> a, std::span<double> u) {
  if (a.size() != box.lo.size() || u.size() != box.lo.size()) {
    throw FamilyError("scale_to_box: the box has " + std::to_string(box.lo.size()) +
                      " coordinates, the action " + std::to_string(a.size()) + " and the output " +
                      std::to_string(u.size()));
  }
  for (std::size_t i = 0; i < a.size(); ++i) u[i] = scale_to_box(box.lo[i], box.hi[i], a[i]);
}

bool TaskFamily::relabel_action(int from_task, std::span<const float> a, int to_task,
                                std::span<float> out) const {
  const ActionBox& from = action_box(from_task);
  const ActionBox& to = action_box(to_task);
  if (a.size() != from.lo.size() || out.size() != to.lo.size() || a.size() != out.size()) {
    throw FamilyError("family '" + name_ + "': relabel_action needs " +
                      std::to_string(from.lo.size()) + " values, got " + std::to_string(a.size()) +
                      " and room for " + std::to_string(out.size()));
  }
  if (from.enable_mask != to.enable_mask) return false;
  // A command is a float policy output scaled in double: this much off a box edge is rounding.
  constexpr double kTolerance = 1e-6;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (from.lo[i] == to.lo[i] && from.hi[i] == to.hi[i]) {
      out[i] = a[i];
      continue;
    }
    const double u = scale_to_box(from.lo[i], from.hi[i], a[i]);
    if (u < to.lo[i] - kTolerance || u > to.hi[i] + kTolerance) return false;
    const double width = to.hi[i] - to.lo[i];
    // A coordinate `to` holds constant: every output commands it; 0 is the policy's centre.
    const double v = width > 0 ? 2.0 * (u - to.lo[i]) / width - 1.0 : 0.0;
    out[i] = static_cast<float>(std::clamp(v, -1.0, 1.0));
  }
  return true;
}

}  // namespace mtrf::host
