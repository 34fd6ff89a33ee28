#pragma once
// `granrt dem CASE.toml`: the DEM run driver, from a case file to a complete run
// directory (README.md, "Outputs: the run directory"; DEM fields and particle snapshots;
// checkpoints and exact restart).
//
// Physics: soft spheres on a rough incline (model.md §2), velocity Verlet with
// linear spring-dashpot normal and Cundall–Strack tangential contacts (engine.hpp).
// Cost: ~ n_moving x t_end / dt particle-steps (dt = dem.dt_over_contact_time x t_c;
// paper stiffness t_c = 1e-4 s gives dt = 2e-6 s, 5e5 steps per simulated second),
// plus the outputs, O(n_moving x kernel cells) each.
//
// Steps:
//   1. Validate: DemParameters::from_case (box against the largest particle + skin,
//      dt against the stability limit of the stiffest pair, sizes/densities > 0),
//      the layer/field grid and, with --restart, the checkpoint against the case. Any
//      InputError here exits 2 before anything is written.
//   2. Run directory: refuses a non-empty one without --force; case.resolved.toml, log.txt.
//   3. Prepare (fresh run): rough base, random placement, settling under untilted
//      gravity, tilt: t = 0. The seed, particle counts and settling time are logged.
//      Restart: the engine state, time series, space-time diagram, layer statistics and
//      their displacement reference are read from the checkpoint; the run continues at
//      the checkpoint's step into the new run directory.
//   4. Step to run.t_end (the shared run loop, run_loop.hpp, decides when outputs, checkpoints
//      and interrupts happen). Output k happens at step round(k output_interval / dt)
//      (and at the final step): a timeseries.csv row, coarse-grained fields
//      (fields/NNNNNN.h5: c, phi, rho_star, u, v, w from diag::analyze_frame — the same
//      reduction as LAMMPS imports — plus the stress sxx, syy, szz, sxy, sxz, syz, p,
//      p_kinetic, tau_yz from stress_field.hpp, same kernel), the layer statistics
//      (data.h5 /layers, layout in layer_statistics.hpp), and every m-th output a
//      particle snapshot (particles/NNNNNN.h5; m = round(dem.snapshot_interval /
//      output_interval), 0 = every output). Grid: nx = diagnostics.field_nx (0: W/d),
//      height 1.25 H (room for the dilated flow), nz = diagnostics.field_nz (0: 1.25 H/d);
//      kernel width dem.coarse_grain_width x d; one layer per cell row of thickness ~d.
//      Progress line every run.progress_interval_s of wall time (percent of the whole
//      run, also after --restart; ETA from this segment's progress: progress.hpp).
//   5. Checkpoints (checkpoints/ckpt_<step>.h5) every run.checkpoint_interval of simulated
//      time and run.checkpoint_wall_s of wall time (checked every chunk of steps), and at
//      the end: EngineState (engine_checkpoint.hpp), /series/csv (text), /spacetime,
//      /layers and /layers_reference. Writing one does not touch the engine, so a run
//      to 2T and a run to T + --restart to 2T end bit-identical (state and every
//      non-wall-clock column of timeseries.csv).
//   6. SIGINT/SIGTERM: the current chunk of steps is finished, a checkpoint and a summary
//      with "interrupted": true are written, exit 1. A failure (overlap above
//      dem.max_overlap, NaN, a particle below the base, a non-finite field) writes a
//      checkpoint of the last good state (end of the previous chunk) and a summary with
//      "failed": <message>, then throws RunError (exit 1) naming time and particles.
//   7. summary.json (diag::build_summary plus DEM extras: particle counts, particle-steps/s,
//      settle time, max overlap over d, escaped particles, wall-time profile) and figures.
//
// timeseries.csv columns: t (s), si, lateral_rms, vrms, max_transverse_speed,
// mean_downslope_speed (m/s, mass-weighted), kinetic_energy (J, translation + rotation),
// contacts (pairs in contact at the output step), max_overlap_over_d (same step),
// virial_zz_ratio = int szz dV / sum_i m_i z_i g cos(theta): the virial theorem
// (sum_c l_z F_z + sum m v_z^2 = sum m z g cos(theta) + d/dt sum m z v_z) makes it 1 in
// equilibrium and on time average in steady flow (at t = 0 the contact forces still
// balance the untilted gravity: 1 / cos(theta)),
// escaped (particles above dem.escape_height), steps (since t = 0), list_builds,
// particle_steps_per_s (moving particles x steps / wall s since the previous output) and
// wall_s (wall time since this process started the run); the last two are wall clock.
//
// Run: granrt dem cases/dem_small_H10_R1.5.toml [--out DIR] [--force] [--restart CKPT]
#include "granrt/case.hpp"
#include "granrt/diagnostics/particle_frame.hpp"
#include "granrt/run_options.hpp"

namespace granrt::dem {

class Engine;

/// Columns of the DEM timeseries.csv, in order (the wall-clock ones are the last two).
/// The shear cell (dem.cell = "shear") adds lid_height (m, the lid grains' centre plane
/// above the base's) and lid_pressure (Pa, the grains' normal force on the lid over W L;
/// mean over the output interval; equals dem.shear_pressure on average in steady shear)
/// before them.
const std::vector<std::string>& dem_timeseries_columns(bool shear_cell = false);

/// The engine's particles as the shared diagnostics see them (diagnostics/particle_frame.hpp):
/// positions wrapped into the periodic box, velocities, radii, species; time t.
diag::ParticleFrame particle_frame(const Engine& e, double t);

/// Run the DEM case `c` end to end (steps above). Returns 0, or 1 when interrupted;
/// throws InputError (exit 2) for bad input before writing, RunError (exit 1) on failure.
int run_dem(const Case& c, const RunOptions& opt);

}  // namespace granrt::dem
