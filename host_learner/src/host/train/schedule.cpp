#include "mtrf/host/schedule.hpp"

#include <stdexcept>

namespace mtrf::host {
namespace {

// The task whose success leaves the system where the forward task starts: the first declared
// edge into the forward task from a task that is not the perturbation task.
int predecessor_of(const TaskFamily& f, int task) {
  for (const auto& [from, to] : f.graph().edges())
    if (to == task && from != task && !f.is_perturbation(from)) return from;
  throw FamilyError("family '" + f.name() + "': no task leads into the forward task '" +
                    f.task_name(task) + "', so the reset controller has nothing to learn");
}

int perturbation_task(const TaskFamily& f) {
  for (int t = 0; t < f.num_tasks(); ++t)
    if (f.is_perturbation(t)) return t;
  return -1;
}

}  // namespace

Method parse_method(const std::string& name) {
  if (name == "mtrf") return Method::Mtrf;
  if (name == "sac") return Method::Sac;
  if (name == "reset_controller") return Method::ResetController;
  if (name == "perturbation") return Method::Perturbation;
  throw std::invalid_argument("unknown method '" + name +
                              "' (known: mtrf, sac, reset_controller, perturbation)");
}

const char* to_string(Method m) {
  switch (m) {
    case Method::Mtrf: return "mtrf";
    case Method::Sac: return "sac";
    case Method::ResetController: return "reset_controller";
    case Method::Perturbation: return "perturbation";
  }
  return "unknown";
}

Schedule::Schedule(Method method, const TaskFamily& family, int sac_task)
    : method_(method), family_(&family) {
  if (sac_task >= 0 && method != Method::Sac)
    throw FamilyError(std::string("a task of its own is for the sac method only, not ") +
                      to_string(method));
  const int fwd = family.forward_task();
  switch (method) {
    case Method::Mtrf:
      for (int t = 0; t < family.num_tasks(); ++t)
        slots_.push_back({family.task_name(t), t, t, family.is_perturbation(t)});
      break;
    case Method::Sac: {
      const int t = sac_task >= 0 ? sac_task : fwd;
      slots_.push_back({family.task_name(t), t, t, false});
      break;
    }
    case Method::ResetController: {
      const int pre = predecessor_of(family, fwd);
      slots_.push_back({family.task_name(fwd), fwd, fwd, false});
      slots_.push_back({"reset", pre, pre, false});
      break;
    }
    case Method::Perturbation: {
      const int p = perturbation_task(family);
      slots_.push_back({family.task_name(fwd), fwd, fwd, false});
      slots_.push_back({"perturb", fwd, p >= 0 ? p : fwd, true});
      break;
    }
  }
}

int Schedule::slot_index(const std::string& name) const {
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].name == name) return static_cast<int>(i);
  return -1;
}

int Schedule::next(int finished, TaskState s) const {
  switch (method_) {
    case Method::Mtrf: {
      s.prev_task = finished >= 0 ? family_->task_name(finished) : "";
      const int chosen = family_->select(s);
      family_->graph().check_transition(finished, chosen);
      return chosen;
    }
    case Method::Sac: return 0;
    case Method::ResetController:
    case Method::Perturbation: return finished == 0 ? 1 : 0;
  }
  return 0;
}

}  // namespace mtrf::host
