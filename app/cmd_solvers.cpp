// granrt continuum | dem | stability | map | calibrate: load and validate the
// case (exit 2 on bad input before anything is written), then hand over to the
// solver library.
#include <iostream>

#include "commands.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/continuum_run.hpp"
#include "granrt/dem/dem_run.hpp"
#include "granrt/errors.hpp"
#include "granrt/run_directory.hpp"

namespace granrt::cmd {

static Case load(const cli::Args& a) { return load_case(a.positional.at(0), a.sets); }

static int not_built(const std::string& what) {
  throw RunError(what + " is not part of this build yet (see the open issues); the case file was validated");
}

int continuum(const cli::Args& a) {
  const Case c = load(a);
  return continuum::run_continuum(c, a.run);
}

int dem(const cli::Args& a) {
  const Case c = load(a);
  if (!a.run.export_lammps.empty()) throw RunError("--export-lammps is not available yet");
  return dem::run_dem(c, a.run);
}

int stability(const cli::Args& a) {
  const Case c = load(a);
  return not_built("the linear stability analysis");
}

int map(const cli::Args& a) {
  const Case c = load(a);
  return not_built("the instability map");
}

int calibrate(const cli::Args& a) {
  if (!a.suite.empty()) (void)load_case(a.suite, a.sets);
  return not_built("the calibration");
}

}  // namespace granrt::cmd
