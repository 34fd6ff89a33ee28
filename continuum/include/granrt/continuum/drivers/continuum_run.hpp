#pragma once
// `granrt continuum CASE.toml`: the 2D x–z continuum model, end to end.
//
// Equations (model.md §4), periodic in x (width W), 0 <= z <= H:
//   dc/dt + div(c u) + d/dz(w_s c (1 - c)) = div(D grad c)          (transport.hpp)
//   -grad p' + div(eta_t (grad u + grad u^T)) + (rho(c) - <rho>) g_z = 0,  div u = 0
//   base flow: lithostatic p, mu(I) = tan(theta) column by column -> gammadot, v, eta
// Steps of the driver:
//   1. resolve the case, load the calibration, build the grid
//   2. initial concentration (or the checkpoint's state on --restart)
//   3. base flow + closures -> face coefficients w_s, D_x, D_z
//   4. Stokes solver for the transverse flow, called by the integrator for each explicit stage
//   5. ARKODE IMEX integration (diffusion implicit, advection + segregation explicit)
//   6. every output_interval: diagnostics (shared library), fields, time series, checkpoints
//      (when: the shared run loop, run_loop.hpp; each output one interval after the previous)
//   7. summary.json and figures
// Under mpirun -n P (P <= continuum.nx): one run, distributed over the P ranks in x-slabs of cell
// columns (transport/column_slab.hpp): each rank integrates its own cells (ARKODE on a parallel
// N_Vector, two ghost columns exchanged per evaluation), computes their closures and column base
// flow, and solves the Stokes problem split in the same slabs (PETSc DMStag, MUMPS or fieldsplit +
// BoomerAMG), getting back its own face velocities. Each rank builds its own columns of the initial
// state. At outputs each diagnostic is reduced from the ranks' own columns to rank 0 (sums over the
// cells, per-column profiles, the rolls' regions labelled per rank: drivers/output_diagnostics.hpp),
// which writes the time series and summary; the field snapshots and checkpoints are written
// collectively (parallel HDF5, each rank its own columns of the same datasets, h5_file.hpp), the
// checkpoint of a failure common to all ranks too; checkpoint and interrupt decisions are taken by
// all ranks together. A checkpoint holds the whole state in the serial
// layout, and a restart reads each rank's own columns of it, so a run restarts on any number of
// ranks. A case whose transport
// cannot be split (the full 2D base flow, fewer than two columns per rank) keeps the transport
// replicated and only the Stokes solve distributed. A failure on some ranks only does not hang the
// job: it is aborted with the failing rank's message (granrt/collective_failure.hpp).
// Cost: per explicit stage one Stokes solve of 3 nx nz unknowns (direct LU up to 64^2
// cells, fieldsplit-AMG above), O(nx nz) transport.
#include "granrt/case.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/run_options.hpp"

namespace granrt::continuum {

/// Checks that need more than the schema, done before anything is written: the grid fits in
/// memory and the calibration file loads. Throws InputError.
void check_continuum_inputs(const Case& c);

/// The continuum grid of a case: continuum.nx x continuum.nz cells over geometry.W x geometry.H
/// (InputError if the grid is too small or too large for memory).
diag::Grid continuum_grid(const Case& c);

/// Run the continuum model; returns the exit status (0). Throws InputError / RunError.
int run_continuum(const Case& c, const RunOptions& opt);

}  // namespace granrt::continuum
