#pragma once
// What an MPI launcher (mpirun / mpiexec / srun) tells each process it starts, read from the
// environment before MPI is initialised: Open MPI sets OMPI_COMM_WORLD_SIZE / _RANK, MPICH's
// Hydra and Slurm's PMI set PMI_SIZE / PMI_RANK.
//
// `granrt map` spreads its work over ranks (one map point per rank at a time) and `granrt
// continuum` one run (its Stokes solve distributed over the ranks, rank 0 writing). Every other
// command runs the whole case in one process: under `mpirun -n P` each rank would run the same
// case and write the same run directory. Those commands refuse a parallel launch (exit 2) with a
// message saying what to do instead. The launch itself: granrt/launch.hpp.
#include <string>

#include "granrt/launch.hpp"

namespace granrt::cli {

/// InputError (on rank 0; other ranks exit 2 silently) if `command` cannot use the ranks.
void refuse_parallel_launch(const std::string& command);

}  // namespace granrt::cli
