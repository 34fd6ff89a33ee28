// Refuse an MPI launch for the single-process commands (see parallel_launch.hpp).
#include "parallel_launch.hpp"

#include <cstdlib>
#include <string>

#include "granrt/errors.hpp"

namespace granrt::cli {

static int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return (end && *end == '\0' && x >= 0 && x < (1L << 30)) ? static_cast<int>(x) : fallback;
}

LaunchInfo launch_info() {
  LaunchInfo li;
  li.world_size = env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1));
  li.rank = env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0));
  return li;
}

void refuse_parallel_launch(const std::string& command) {
  if (command == "map") return;  // parallel over map points
  const LaunchInfo li = launch_info();
  if (li.world_size <= 1) return;
  if (li.rank != 0) std::exit(kExitBadInput);  // one message, from rank 0
  throw InputError("granrt " + command + " was launched on " + std::to_string(li.world_size) +
                   " MPI ranks, but it runs a case in one process: every rank would run the whole case "
                   "into the same run directory. Run it without mpirun (threads: dem.threads for the DEM); "
                   "`mpirun -n P granrt map` spreads map points over ranks; the continuum is not distributed "
                   "over ranks yet");
}

}  // namespace granrt::cli
