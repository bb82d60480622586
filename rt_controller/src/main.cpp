// rt_controller: the hard real-time joint controller process (DESIGN.md §4, §6).

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "mtrf/rt_controller/config_check.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rt_controller: hard real-time joint controller (1 kHz PD, limiter, safety)"};
  std::string robot_path;
  bool check_only = false;
  app.add_option("--robot", robot_path, "robot description YAML (config/robots/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_flag("--check-config", check_only,
               "validate the robot description, print the bus-load budget and exit (0: ok)");
  CLI11_PARSE(app, argc, argv);

  const mtrf::rt::ConfigCheck check = mtrf::rt::check_config(robot_path);
  std::fputs(check.report.c_str(), stdout);
  if (!check.ok) {
    std::fprintf(stderr, "rt_controller: configuration refused: %s\n", robot_path.c_str());
    return 1;
  }
  if (check_only) return 0;
  std::fprintf(stderr,
               "rt_controller: the control loop is not built yet (issue 4); only --check-config "
               "is available\n");
  return 2;
}
