#pragma once
// What an MPI launcher (mpirun / mpiexec / srun) tells each process it starts, read from the
// environment before MPI is initialised: Open MPI sets OMPI_COMM_WORLD_SIZE / _RANK, MPICH's
// Hydra and Slurm's PMI set PMI_SIZE / PMI_RANK. Without a launcher: one rank, rank 0.
//
// A run spread over ranks (`mpirun -n P granrt continuum`: the transport and the Stokes solve
// distributed in x-slabs, the diagnostics on the gathered field, drivers/continuum_run.hpp) writes its
// run directory from rank 0 only: RunDirectory, RunOutput and Checkpointer do nothing on the other
// ranks (is_output_rank()), except in the files every rank writes its own part of collectively
// (RunOutput::write_field_columns, Checkpointer::write with a communicator; h5_file.hpp).
namespace granrt {

struct LaunchInfo {
  int world_size = 1;  ///< 1 when not started by an MPI launcher
  int rank = 0;
};

LaunchInfo launch_info();

/// True on rank 0 of a parallel launch and in every serial process.
bool is_output_rank();

}  // namespace granrt
