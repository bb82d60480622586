// Prints the bus budget of the docs/design.md §7 reference layouts (the controller's --check-config prints
// the same table for the robot YAML). Exit status 0 if the chosen layout passes, 1 if refused.
//   mtrf_can_budget [--classic] [--hz N] [--max-load F]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "mtrf/hw/budget.hpp"
#include "mtrf/hw/reference_layout.hpp"

int main(int argc, char** argv) {
  bool classic = false;
  unsigned hz = 1000;
  double max_load = mtrf::hw::kDefaultMaxBusLoad;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--classic") == 0) {
      classic = true;
    } else if (std::strcmp(argv[i], "--hz") == 0 && i + 1 < argc) {
      hz = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    } else if (std::strcmp(argv[i], "--max-load") == 0 && i + 1 < argc) {
      max_load = std::strtod(argv[++i], nullptr);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--classic] [--hz N] [--max-load F]\n"
                   "  bus budget of the reference layout: three CAN FD buses, or with --classic\n"
                   "  all 23 joints on one classic 1 Mbit/s bus\n",
                   argv[0]);
      return 2;
    }
  }
  try {
    const auto layout =
        classic ? mtrf::hw::reference_single_classic_layout() : mtrf::hw::reference_fd_layout();
    const auto report = mtrf::hw::budget(layout, hz, max_load);
    std::fputs(mtrf::hw::format_budget_table(report).c_str(), stdout);
    return report.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mtrf_can_budget: %s\n", e.what());
    return 2;
  }
}
