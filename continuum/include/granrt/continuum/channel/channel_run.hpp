#pragma once
// `granrt channel CASE.toml`: the experiment's steady channel (docs/channel.md).
//
// A homogeneous (or any [initial]) mixture enters at y = 0 and flows down a channel of length
// channel.length. Steady state, y along the flow, the transverse x–z problem marched in y:
//   v(x, z) dc/dy + div(c u) + d/dz(w_s c (1 - c)) = div(D grad c)          (channel/channel_carrier.hpp)
//   -grad p' + div(eta_t (grad u + grad u^T)) + (rho(c) - <rho>) g_z = 0,  div u = 0  at every y
// i.e. the periodic model (drivers/continuum_run.hpp) with d/dt -> v d/dy: the same closures, transport
// operator, Stokes solver and ARKODE integrator (ContinuumModel), with the integrator's per-cell
// rate weight 1/v. v is the inlet base flow (velocity = "profile") or its area mean ("uniform",
// where c(y) = c_periodic(t = y / V)).
// Side walls: the wide-channel approximation. x stays periodic (the grid and the Stokes operator
// are periodic): no side-wall friction, no lateral shear of v, no wall boundary layers of c. It
// fails for channels narrower than a few H, where wall friction slows the flow near the walls
// and v(x) shear disperses c along y (docs/channel.md).
// Steps of the driver:
//   1. resolve the case, check the channel inputs (InputError), build the model and the grid
//   2. inlet state ([initial]), carrier speed v from the inlet's base flow, rate weight 1/v
//   3. march in y with ARKODE to each station y_s = s L / N, s = 1..N (channel.stations)
//   4. at each station: SI, c_bar, lateral rms A, bands, transverse flow, large-grain flux
//      sum v c dx dz; fields c, u, w, v, phi, eta; the surface row c(x, z = H - dz/2) (plan view)
//   5. final checkpoint; summary.json: the three downstream positions (channel/channel_positions.hpp), the carrier speed,
//      the assumptions; figures by scripts/plot_channel.py
// Time-like options map to y through the slowest cell: continuum.max_dt and min_dt bound the
// residence time dy / v_min of one step (so for velocity = "uniform" the march takes the periodic
// run's steps times V).
// The march runs on the shared run loop (run_loop.hpp) with y for t (channel/channel_schedule.hpp):
// progress lines, SIGINT/SIGTERM, checkpoints of the march (channel/channel_march.hpp) and
// `--restart CHECKPOINT`, which continues the march exactly as if never stopped.
// Cost: like a periodic run to t = L / v_min in steps (the bottom cell's small v sets the explicit
// step), one Stokes solve of 3 nx nz unknowns per explicit stage.
#include "granrt/case.hpp"
#include "granrt/run_options.hpp"

namespace granrt::continuum {

/// Checks before anything is written: the channel is at least one transverse cell long, at least one
/// grain wide, the continuum inputs (check_continuum_inputs). Throws InputError naming the key.
void check_channel_inputs(const Case& c);

/// Run the channel; returns the exit status (0; 1 after an interrupt). Throws InputError / RunError.
int run_channel(const Case& c, const RunOptions& opt);

}  // namespace granrt::continuum
