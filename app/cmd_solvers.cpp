// granrt continuum | channel | dem | stability | map | calibrate: load and validate the
// case (exit 2 on bad input before anything is written), then hand over to the
// solver library.
#include <mpi.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "granrt/calibration/calibrate_runs.hpp"
#include "granrt/calibration/calibration_suite.hpp"
#include "granrt/calibration/segregation_fit.hpp"
#include "granrt/continuum/drivers/a_priori_test.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/case.hpp"
#include "granrt/continuum/channel/channel_run.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/continuum/maps/instability_map.hpp"
#include "granrt/continuum/maps/nonlinear_map_point.hpp"
#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/continuum/stability/linear_map_point.hpp"
#include "granrt/continuum/stability/stability_run.hpp"
#include "granrt/dem/dem_run.hpp"
#include "granrt/dem/lammps_export.hpp"
#include "granrt/errors.hpp"
#include "granrt/run_directory.hpp"
#include "lammps_engine.hpp"

namespace granrt::cmd {

static Case load(const cli::Args& a) { return load_case(a.positional.at(0), a.sets); }

int continuum(const cli::Args& a) {
  const Case c = load(a);
  return continuum::run_continuum(c, a.run);
}

int channel(const cli::Args& a) {
  const Case c = load(a);
  return continuum::run_channel(c, a.run);
}

int dem(const cli::Args& a) {
  const Case c = load(a);
  if (a.engine == "lammps") return dem_with_lammps(c, a);
  if (!a.run.export_lammps.empty()) {
    // The same particles at t = 0 (after granrt's own settling) as a LAMMPS deck.
    dem::export_lammps(c, a.run.export_lammps, a.run.force);
    if (!a.run.quiet)
      std::cout << "granrt dem: LAMMPS deck in " << a.run.export_lammps << "/in.granrt (run `lmp -in in.granrt` there, then `granrt analyze "
                << a.run.export_lammps << "`)\n";
    return 0;
  }
  return dem::run_dem(c, a.run);
}

int stability(const cli::Args& a) { return continuum::stability::run_stability(load(a), a.run); }

int map(const cli::Args& a) {
  const Case c = load(a);  // bad case file or --set: exit 2 before anything runs
  continuum::MapSpec spec;
  spec.case_path = a.positional.at(0);
  spec.sets = a.sets;
  spec.method = a.method;
  for (const auto& v : a.vary) spec.axes.push_back({v.key, v.start, v.stop, v.n});
  continuum::PointEvaluator eval;
  continuum::MapOptions mo;
  mo.out_dir = a.run.out_dir.empty() ? "runs/" + c.name + "-map-" + a.method : a.run.out_dir;
  mo.force = a.run.force;
  mo.quiet = a.run.quiet;
  if (a.method == "nonlinear") {
    // Cheap resolution per point unless the user chose one.
    auto has = [&](const std::string& k) {
      for (const auto& s : a.sets)
        if (s.rfind(k + "=", 0) == 0) return true;
      return false;
    };
    if (!has("continuum.nx")) spec.sets.push_back("continuum.nx=" + std::to_string(continuum::kMapNx));
    if (!has("continuum.nz")) spec.sets.push_back("continuum.nz=" + std::to_string(continuum::kMapNz));
    eval = continuum::nonlinear_map_point;
    mo.thread_safe = false;  // PETSc solves: parallel over MPI ranks, not threads
  } else {
    eval = continuum::stability::linear_map_evaluator();
    mo.thread_safe = true;  // Eigen eigenproblems per point: OpenMP threads within a rank
  }
  continuum::PetscSession::ensure_initialized();  // also initialises MPI for mpirun -n P
  const int failed = continuum::run_map(spec, eval, mo);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    continuum::stability::make_map_figures(mo.out_dir);
    if (failed > 0) std::cerr << "granrt map: " << failed << " point(s) failed; reasons in " << mo.out_dir << "/map.csv\n";
  }
  return 0;
}

int apriori(const cli::Args& a) {
  continuum::APrioriOptions o;
  o.window_s = a.window_given ? a.window_s : 2.5;
  o.every_s = a.every_s;
  return continuum::run_a_priori(a.positional.at(0), a.sets, o, a.run);
}

int calibrate(const cli::Args& a) {
  if (!a.suite.empty()) {
    (void)load_case(a.suite, a.sets);  // bad suite case: exit 2 before any DEM run
    if (a.plan_only) {
      std::cout << calibration::suite_plan_text(a.suite, a.run.out_dir);
      return 0;
    }
    return calibration::run_calibration_suite(a.suite, a.run.out_dir, a.run.force, dem::run_dem);
  }
  calibration::CalibrationOptions opt;
  if (!a.fit_list.empty()) opt.fit = calibration::parse_fit_list(a.fit_list);
  opt.base = a.base_calibration;
  opt.segregation_law = a.segregation_law;
  if (a.until_s > 0) opt.until_s = a.until_s;
  opt.segregation_from_cells = a.cells;
  opt.collective_candidates = a.collective || a.segregation_law.find("/collective") != std::string::npos;
  opt.column_si_candidates = a.column_si || a.segregation_law.find("/column_si") != std::string::npos;
  opt.wall_candidates = a.wall || a.segregation_law.find("/wall") != std::string::npos;
  if (a.from_s >= 0) opt.from_s = a.from_s;
  if (!opt.segregation_law.empty()) {  // a bad label: exit 2 before reading runs
    std::string labels;
    bool known = false;
    for (const auto& c : calibration::all_segregation_candidates(true, true, true)) {
      labels += (labels.empty() ? "" : ", ") + c.label();
      known = known || c.label() == opt.segregation_law;
    }
    if (!known) throw InputError("granrt calibrate: --law '" + opt.segregation_law + "' is not a candidate law (" + labels + ")");
    if (opt.fit.count("segregation") == 0) throw InputError("granrt calibrate: --law needs segregation among the fitted closures (--fit)");
  }
  if (!opt.base.empty()) (void)continuum::load_calibration(opt.base);  // a bad base: exit 2 before reading runs
  return calibration::run_calibrate(a.positional, a.run.out_dir, a.run.force, opt);
}

}  // namespace granrt::cmd
