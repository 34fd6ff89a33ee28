#pragma once
// Import of a LAMMPS run of an exported granrt case into the run-directory
// contract, through the same diagnostics as granrt's own DEM.
//
// Contract with the exporter (`granrt dem CASE --export-lammps DIR`):
//   DIR/case.resolved.toml   the case (with its seed) the deck was made from
//   DIR/in.granrt            the LAMMPS input; coordinates are granrt's (z = 0 at the bed
//                            reference plane, y downslope), `reset_timestep 0` at t = 0
//   DIR/dump.granrt.<step>   `dump ... custom N dump.granrt.* id type radius x y z vx vy vz`
//                            with type 1 = small, 2 = large, 3 = base (frozen)
// `granrt analyze DIR` then writes summary.json, timeseries.csv, data.h5, data.xdmf,
// fields/ and figures/ into DIR, with solver = "lammps". A run that has not reached run.t_end
// (still going, or stopped) is imported up to its last complete dump and marked interrupted in
// summary.json; a half-written last dump is left out.
//   DIR/profiles.<small|large>.granrt[.from<step>]   the deck's layer profiles (fix ave/chunk,
//                            lammps_export.hpp), optional: read into data.h5 /profiles (below)
#include <string>
#include <vector>

#include "granrt/diagnostics/particle_frame.hpp"

namespace granrt::dem {

/// True when DIR looks like an exported LAMMPS case (in.granrt + case.resolved.toml).
bool is_lammps_dir(const std::string& dir);

/// Parse one LAMMPS text dump file (one or more snapshots). Times = step * dt.
/// Throws InputError naming the file and line on malformed input.
std::vector<diag::ParticleFrame> read_lammps_dump(const std::string& path, double dt);

/// True when DIR has no imported data.h5 yet, or its dump.granrt.* and profiles.* files (names, sizes,
/// modification times) differ from those the last import read, recorded in lammps_import.manifest.
/// A manifest rather than a comparison of times: file times tick coarsely (a kernel tick), so a
/// dump rewritten within a tick of the import would look older than it.
bool lammps_dumps_changed_since_import(const std::string& dir);

/// The layer profiles of one species (fix ave/chunk of the exported deck): per output (rows,
/// t = step * dt) and layer (columns, centre heights z): grain count, number density (1/m^3),
/// mean velocity (m/s). Every file of the species in DIR (the run's and its continuations'
/// profiles.<species>.granrt.from<step>) merged by step, a continuation's rows replacing the
/// steps it re-ran; a half-written last output of a file is left out. Empty when DIR has none.
/// InputError naming the file and line on malformed input or a changed layer count.
struct LammpsProfiles {
  std::vector<double> t, z;
  std::vector<double> count, number_density, vx, vy, vz;  ///< t.size() x z.size(), row-major
};
LammpsProfiles read_lammps_profiles(const std::string& dir, const std::string& species, double dt);

/// Convert DIR (see contract above) into a granrt run directory in place. With profiles, data.h5
/// also holds /profiles: t, z, <species>/{count, number_density, vx, vy, vz}, and c (the
/// large grains' share of the solid volume, nominal diameters) and phi (solid fraction) per layer.
void import_lammps_run(const std::string& dir, bool quiet);

}  // namespace granrt::dem
