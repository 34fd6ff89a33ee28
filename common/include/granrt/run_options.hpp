#pragma once
// Options of a solver run that come from the command line, not the case file.
#include <string>
#include <vector>

namespace granrt {

struct RunOptions {
  std::string out_dir;                  ///< run directory (default: RunDirectory::default_path)
  bool force = false;                   ///< allow writing into a non-empty run directory
  std::string restart;                  ///< checkpoint to continue from ("" = fresh start)
  std::vector<std::string> petsc_args;  ///< options after "--" (continuum only)
  std::string export_lammps;            ///< dem: write a LAMMPS deck here at t = 0 and stop
  bool quiet = false;                   ///< no progress lines (tests)
};

}  // namespace granrt
