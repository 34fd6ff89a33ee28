#pragma once
// `granrt stability CASE.toml`: the frozen-time linear stability analysis of the case
// (stability_analysis.hpp) written as a run directory (README "Outputs"):
//
//   case.resolved.toml, log.txt
//   timeseries.csv / data.h5   one row per frozen time: t, si (base state), sigma_max_per_s,
//                              k_max_per_m, lambda_max_over_H, accumulated_growth,
//                              linear_amplitude = A_noise exp(G) (capped at 10 A_onset)
//   stability.h5               /t, /si, /k (n_t x n_k), /sigma, /sigma_imag (n_t x n_k),
//                              /sigma_max, /k_max, /lambda_max_over_H, /accumulated_growth,
//                              /interior, /z (uniform, m), /base/{c,rho,eta,gammadot} (n_t x n_z),
//                              /mode/{c,psi,w}_{re,im} (n_t x n_z): leading mode at k_max,
//                              max |c^| = 1; attributes onset_time_s (-1: none), H, ...
//   summary.json               solver = "stability", unstable, onset_time_s, wavelength_over_H,
//                              growth_rate_max_per_s, linearly_unstable, si.{initial,max,t_max_s,final}, ...
//   figures/                   scripts/plot_stability.py: sigma_k.png, sigma_kt.png,
//                              eigenfunction.png, growth.png
// SIGINT/SIGTERM: stops after the current frozen time, writes everything with
// "interrupted": true and returns kExitRunFailed.
#include "granrt/case.hpp"
#include "granrt/run_options.hpp"

namespace granrt::continuum::stability {

/// Run the analysis and write the run directory. Returns the exit status (0, or 1 if
/// interrupted). Throws InputError (bad case/options, before anything is written) or RunError.
int run_stability(const Case& c, const RunOptions& options);

/// Run scripts/plot_stability.py on a stability run directory (Debian python3 with matplotlib
/// and h5py). $GRANRT_STABILITY_PLOT_SCRIPT overrides the script. False (reason on stderr) if not possible.
bool make_stability_figures(const std::string& run_dir);

/// Run scripts/plot_map.py on a `granrt map` output directory (heat maps with the stability
/// boundary, or the 1D plot). $GRANRT_MAP_PLOT_SCRIPT overrides the script.
bool make_map_figures(const std::string& map_dir);

}  // namespace granrt::continuum::stability
