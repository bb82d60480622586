#include "mtrf/sac/threads.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace mtrf::sac {

int set_num_threads(int n) {
  if (n < 1)
    throw std::invalid_argument("set_num_threads: n is " + std::to_string(n) + ": must be >= 1");
  Eigen::setNbThreads(n);
  return Eigen::nbThreads();
}

int num_threads() {
  return Eigen::nbThreads();
}

}  // namespace mtrf::sac
