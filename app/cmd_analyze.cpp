// granrt analyze RUN_DIR: recompute summary.json and figures from stored data.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "granrt/atomic_file.hpp"
#include "granrt/dem/lammps_import.hpp"
#include "granrt/diagnostics/band_history.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/run_output.hpp"
#include "granrt/run_record.hpp"

namespace granrt::cmd {

int analyze(const cli::Args& a) {
  // A LAMMPS deck directory exported by `granrt dem --export-lammps` becomes a run directory,
  // and is imported again when its dumps changed since (a run analysed while it goes on, or a dump replaced).
  if (dem::is_lammps_dir(a.positional.at(0)) && dem::lammps_dumps_changed_since_import(a.positional.at(0))) {
    dem::import_lammps_run(a.positional.at(0), a.run.quiet);
    return 0;
  }
  const RunRecord r = load_run(a.positional.at(0));
  Json s = summarize(r);
  s["analyzed"] = true;
  check_finite(s);
  write_file_atomic(r.dir + "/summary.json", json_text(s));
  if (!r.spacetime.rows().empty())
    write_file_atomic(r.dir + "/bands.csv",
                      diag::band_tracks_csv(diag::band_history(r.spacetime, r.series.column("t"), r.series.column("si"),
                                                               diag::band_history_options(r.the_case, r.solver))));
  const bool figs = make_figures(r.dir);
  if (!a.run.quiet)
    std::cout << "granrt analyze: " << r.dir << "/summary.json rewritten" << (figs ? ", figures in " + r.dir + "/figures" : "")
              << "\n";
  return 0;
}

}  // namespace granrt::cmd
