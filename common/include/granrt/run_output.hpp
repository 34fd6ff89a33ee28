#pragma once
// Writes the run-directory contract for every solver, the same way:
//
//   data.h5        /case (attrs: resolved_toml, hash, solver, granrt_version)
//                  /grid/x, /grid/z            cell centres (m)
//                  /timeseries/<column>        every timeseries.csv column
//                  /spacetime/t, /spacetime/c_bar  (n_t x nx) depth-averaged c
//                  /snapshots/t                times of the field snapshots
//   fields/NNNNNN.h5   one snapshot: /c, /u, /w, /v, /phi, /rho_star, ... (nz x nx), attr time;
//                      profiles along x (nx): /surface_height (m, diagnostics/free_surface.hpp)
//   particles/NNNNNN.h5 (DEM) /position (n x 3), /radius, /species, /velocity (n x 3)
//   data.xdmf      temporal collection over the snapshots (ParaView opens it)
//   bands.csv      the band tracks from the onset: t_s, id, centre_m, width_m, amplitude, merged
//                  (diagnostics/band_history.hpp; rewritten with data.h5)
//   timeseries.csv first row: column names
//
// data.h5, timeseries.csv and data.xdmf are rewritten atomically at every
// update(), snapshots are written once each: a killed run leaves only complete files.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/json.hpp"
#include "granrt/timeseries.hpp"

namespace granrt {

class Case;
class RunDirectory;

struct ParticleSnapshot {
  std::vector<double> position;  ///< n x 3 (x, y, z), m
  std::vector<double> velocity;  ///< n x 3, m/s
  std::vector<double> radius;    ///< n, m
  std::vector<int32_t> species;  ///< n: 0 small, 1 large, 2 base
};

class RunOutput {
 public:
  RunOutput(RunDirectory& dir, const Case& c, const diag::Grid& grid, std::string solver);

  /// Write one field snapshot (all fields on `grid`, nz x nx) at time t, with profiles along x
  /// (size nx each; an empty profile is not written).
  void write_fields(double t, const std::map<std::string, const diag::Field*>& fields,
                    const std::map<std::string, const std::vector<double>*>& x_profiles = {});
  /// The same snapshot written collectively by every rank of comm (h5_file.hpp), each giving its
  /// own block of columns `own` of every field (nz rows); the x profiles are rank 0's (the other
  /// ranks' are not read). Same file layout as write_fields. Collective.
  void write_field_columns(double t, const std::map<std::string, const std::vector<double>*>& blocks,
                           const ColumnBlock& own, MPI_Comm comm,
                           const std::map<std::string, const std::vector<double>*>& x_profiles = {});
  /// Write one particle snapshot at time t (DEM).
  void write_particles(double t, const ParticleSnapshot& p);
  /// Rewrite data.h5, timeseries.csv, bands.csv (the band tracks, band_history.hpp) and data.xdmf
  /// from the current series. `extra`, if
  /// given, adds solver-specific datasets to data.h5 before it is closed (DEM: /layers).
  void update(const TimeSeries& series, const diag::SpaceTime& st,
              const std::function<void(H5File&)>& extra = {});
  /// Write summary.json (checked finite), then run the plotting script (scripts/plot_run.py).
  void finish(const Json& summary, bool make_figures = true);

  const std::vector<double>& snapshot_times() const { return field_times_; }

 private:
  void write_xdmf();
  RunDirectory& dir_;
  const Case& case_;
  diag::Grid grid_;
  std::string solver_;
  std::vector<double> field_times_;
  std::vector<std::vector<std::string>> field_names_;
  std::vector<double> particle_times_;
  std::vector<size_t> particle_counts_;
};

/// Run scripts/<script> (default plot_run.py; GRANRT_PLOT_SCRIPT overrides the path) on a run
/// directory (if python3 with matplotlib and h5py is available).
/// Returns false (and says why on stderr) when plotting was not possible.
bool make_figures(const std::string& run_dir, const std::string& script = "plot_run.py");

}  // namespace granrt
