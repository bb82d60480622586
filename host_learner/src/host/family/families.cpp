// make_family / family_names: the registry of task families.
//
// Each family lives in its own pair of files, src/host/family/<name>_family.cpp and
// include/mtrf/host/family/<name>_family.hpp, the header declaring
//   std::unique_ptr<TaskFamily> make_<name>_family(const std::string& yaml_path);
// The source files are globbed by host_learner/CMakeLists.txt. The families written by another
// engineer (pipe, lightbulb, basketball) join the registry as soon as their header exists, so the
// build never depends on the order in which the families land.
#include <functional>
#include <utility>

#include "mtrf/host/family/pincer_arm_family.hpp"
#include "mtrf/host/family/pincer_family.hpp"
#include "mtrf/host/family/valve_family.hpp"
#include "mtrf/host/task_family.hpp"
#if __has_include("mtrf/host/family/pipe_family.hpp")
#include "mtrf/host/family/pipe_family.hpp"
#define MTRF_HAVE_PIPE_FAMILY 1
#endif
#if __has_include("mtrf/host/family/lightbulb_family.hpp")
#include "mtrf/host/family/lightbulb_family.hpp"
#define MTRF_HAVE_LIGHTBULB_FAMILY 1
#endif
#if __has_include("mtrf/host/family/basketball_family.hpp")
#include "mtrf/host/family/basketball_family.hpp"
#define MTRF_HAVE_BASKETBALL_FAMILY 1
#endif

namespace mtrf::host {
namespace {

using Factory = std::function<std::unique_ptr<TaskFamily>(const std::string& yaml_path)>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> families = {
      {"valve", make_valve_family},
#ifdef MTRF_HAVE_PIPE_FAMILY
      {"pipe", make_pipe_family},
#endif
#ifdef MTRF_HAVE_LIGHTBULB_FAMILY
      {"lightbulb", make_lightbulb_family},
#endif
#ifdef MTRF_HAVE_BASKETBALL_FAMILY
      {"basketball", make_basketball_family},
#endif
      {"pincer", make_pincer_family},
      {"pincer_arm", make_pincer_arm_family},
  };
  return families;
}

}  // namespace

std::vector<std::string> family_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<TaskFamily> make_family(const std::string& name, const std::string& config_dir) {
  for (const auto& [known, factory] : registry()) {
    if (known != name) continue;
    const std::string path =
        (config_dir.empty() ? std::string(".") : config_dir) + "/" + name + ".yaml";
    std::unique_ptr<TaskFamily> family = factory(path);
    // Reset-free training needs every task reachable from every other (docs/design.md §9).
    family->graph().validate(family->name());
    return family;
  }
  std::string known;
  for (const std::string& n : family_names()) known += (known.empty() ? "" : ", ") + n;
  throw FamilyError("no task family '" + name + "' (known: " + known + ")");
}

}  // namespace mtrf::host
