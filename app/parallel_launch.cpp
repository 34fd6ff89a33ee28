// Refuse an MPI launch for the single-process commands (see parallel_launch.hpp).
#include "parallel_launch.hpp"

#include <cstdlib>
#include <string>

#include "granrt/errors.hpp"
#include "granrt/launch.hpp"

namespace granrt::cli {

void refuse_parallel_launch(const std::string& command) {
  if (command == "map") return;        // parallel over map points
  if (command == "continuum") return;  // one distributed Stokes solve (drivers/continuum_run.hpp)
  const LaunchInfo li = launch_info();
  if (li.world_size <= 1) return;
  if (li.rank != 0) std::exit(kExitBadInput);  // one message, from rank 0
  throw InputError("granrt " + command + " was launched on " + std::to_string(li.world_size) +
                   " MPI ranks, but it runs a case in one process: every rank would run the whole case "
                   "into the same run directory. Run it without mpirun (threads: dem.threads for the DEM); "
                   "`mpirun -n P granrt map` spreads map points over ranks and `mpirun -n P granrt continuum` "
                   "distributes one run's Stokes solve");
}

}  // namespace granrt::cli
