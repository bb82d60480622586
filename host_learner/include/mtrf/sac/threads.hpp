#pragma once
// Thread count of Eigen's matrix products (OpenMP), which is process-wide state: every agent in
// the process shares it. Call once at start-up (CLI, benchmark, test fixture), not per agent.
namespace mtrf::sac {

// Sets the thread count (n >= 1) and returns the count now in effect: always 1 when the library
// was built without OpenMP. Throws std::invalid_argument for n < 1.
int set_num_threads(int n);
int num_threads();

}  // namespace mtrf::sac
