#include "wait_policy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace mps2d {

void preferPassiveOpenMpWaiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  // Setting the variable first is also the guard: the new image finds it set.
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Only reached when exec failed: carry on with the policy already in force.
}

}  // namespace mps2d
