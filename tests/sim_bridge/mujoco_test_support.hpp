// Test support for MuJoCo 2.2.2 models: error/warning handlers that never exit, RAII model/data
// handles, and small queries on the model tree. Test-only (throws, allocates).
//
// Why: MuJoCo 2.2.2's default mju_error handler prints and calls exit() (docs/design.md §3), which would
// kill the whole test binary without a GoogleTest report; its warnings only print. Here errors
// throw std::runtime_error (the engine is built with unwind tables, and the XML compiler throws
// through it the same way) and warnings are recorded so a test can require there were none.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace mtrf::test {

// Messages passed to mju_user_warning since the last clear (one process-wide list: MuJoCo's
// handler is a plain global function pointer).
inline std::vector<std::string>& mujoco_warnings() {
  static std::vector<std::string> warnings;
  return warnings;
}

// Installs the handlers above for the lifetime of the object and restores the previous ones.
class MujocoHandlerGuard {
 public:
  MujocoHandlerGuard() : previous_error_(mju_user_error), previous_warning_(mju_user_warning) {
    mju_user_error = [](const char* message) {
      throw std::runtime_error(std::string("MuJoCo error: ") + message);
    };
    mju_user_warning = [](const char* message) { mujoco_warnings().emplace_back(message); };
    mujoco_warnings().clear();
  }
  ~MujocoHandlerGuard() {
    mju_user_error = previous_error_;
    mju_user_warning = previous_warning_;
  }
  MujocoHandlerGuard(const MujocoHandlerGuard&) = delete;
  MujocoHandlerGuard& operator=(const MujocoHandlerGuard&) = delete;

 private:
  void (*previous_error_)(const char*);
  void (*previous_warning_)(const char*);
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads an MJCF file; throws naming the file and MuJoCo's message when it fails, and also when
// the load succeeded with a message (2.2.2 reports compiler warnings that way).
inline ModelPtr load_mjcf(const std::string& path) {
  char message[1024] = "";
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, message, sizeof message));
  if (!model) {
    throw std::runtime_error(path + ": MuJoCo could not load it: " + message);
  }
  if (message[0] != '\0') {
    throw std::runtime_error(path + ": loaded with a message (treated as an error): " + message);
  }
  return model;
}

// True when body is ancestor or equal to descendant in the kinematic tree.
inline bool is_in_subtree(const mjModel& m, int ancestor, int descendant) {
  for (int b = descendant; b > 0; b = m.body_parentid[b]) {
    if (b == ancestor) return true;
  }
  return ancestor == 0;
}

// Whether MuJoCo's contype/conaffinity filter lets two geoms collide (mjCOL_ALL, no explicit
// pairs or excludes): (contype1 & conaffinity2) || (contype2 & conaffinity1).
inline bool bitmasks_allow_contact(const mjModel& m, int geom1, int geom2) {
  return (m.geom_contype[geom1] & m.geom_conaffinity[geom2]) != 0 ||
         (m.geom_contype[geom2] & m.geom_conaffinity[geom1]) != 0;
}

}  // namespace mtrf::test
