// The MPI launch of this process, from the launcher's environment (launch.hpp).
#include "granrt/launch.hpp"

#include <cstdlib>

namespace granrt {

namespace {
int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return (end && *end == '\0' && x >= 0 && x < (1L << 30)) ? static_cast<int>(x) : fallback;
}
}  // namespace

LaunchInfo launch_info() {
  LaunchInfo li;
  li.world_size = env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1));
  li.rank = env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0));
  return li;
}

bool is_output_rank() { return launch_info().rank == 0; }

}  // namespace granrt
