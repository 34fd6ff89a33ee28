#pragma once
// `granrt dem CASE --engine lammps`: the case run by LAMMPS instead of the built-in DEM, for
// boxes too large for one machine (docs/scaling.md). Steps:
//   1. write the deck into the run directory (dem::export_lammps: the same particles, base,
//      contact law and preparation as `granrt dem`) and a SLURM job script `job.slurm`
//      (NP tasks, `srun lmp -in in.granrt`, then `granrt analyze .`);
//   2. unless --prepare-only: run `LAUNCHER lmp -in in.granrt -log log.lammps` there
//      (LAUNCHER = --launcher, or `mpirun -np NP` when NP > 1; the lmp binary is $GRANRT_LMP or
//      `lmp` on PATH);
//   3. turn the dumps into the run-directory contract (dem::import_lammps_run), so that
//      `granrt compare` treats the run like any other.
// A missing lmp or mpirun is bad input (exit 2, naming the Debian package); a LAMMPS run that
// fails is a failed run (exit 1, with the tail of its log).
#include "cli.hpp"

namespace granrt {
class Case;
}

namespace granrt::cmd {

int dem_with_lammps(const Case& c, const cli::Args& a);

}  // namespace granrt::cmd
