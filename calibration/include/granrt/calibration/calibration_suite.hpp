#pragma once
// `granrt calibrate --suite CASE.toml --out FILE.toml`: the DEM runs a calibration
// needs, as overrides of one base case (its materials: d, rho_s, R_d, R_rho, e, mu,
// contact time), then run_calibrate on their directories.
//
// Plan (plan_calibration_suite), small periodic boxes (default H = 10 d, W = 8 d,
// L = 8 d; W and L at least 3 (2 r_max + skin) = 7.05 d for the cell list):
//   rheo_small_thXX    pure small phase (R_d = R_rho = 1), chute at every slope     mu(I), phi(I), kappa
//   rheo_large_thXX    pure large phase (d = R_d d, rho = R_rho rho_s, R = 1)       mu(I), phi_large
//   seg_rRR_cCC        segregation transients, R_d of the case, R_rho = 1, 1.5, 2,
//                      c = 0.25, 0.5, 0.75, chute at segregation_slope_deg          w_s(c, gammadot, p), sign change
//   shear_PP_IXXX      plane-shear cell (dem.cell = "shear", no gravity, lid at shear_pressure)
//                      for PP = small, large, c025, c050, c075 (R_rho of the case) and every
//                      shear_inertial_numbers entry                                 mu(I, c), phi(I, c), kappa
// Why both: a chute flows only between its stopping angle and atan(mu_2), which for a
// 10 d layer means I > 0.15 (measured, docs/calibration.md §5): the upper, flat part of
// mu(I). The shear cell sets I directly (here 0.01-0.3) and keeps a mixture mixed (no gravity:
// no segregation), so it gives mu(I, c) at fixed c, which a segregating chute cannot.
// Each run: t_end_steady (chutes), t_end_segregation, or shear_strain max(1, I / 0.1) /
// gammadot_target (shear, one output per shear_strain_per_output of strain); its own seed
// (base seed + index).
// Slopes must lie between the stopping angle of an H = 10 d layer and the angle where it
// accelerates for ever (checked by the steady-window test of the calibration, which rejects
// a run that never became steady).
//
// A run directory that exists with a summary (not failed, not interrupted) and the planned
// physics (its resolved case hashes equal to the plan's, ignoring title, description, threads
// and progress/checkpoint cadence) is kept: the suite resumes, and `--plan` prints the runs as
// `granrt dem` command lines so they can be run elsewhere or several at a time.
//
// Cost estimate per run: particles N = phi_0 W L H [(1 - c) / (pi d^3/6) + c / (pi d_l^3/6)],
// steps = t_end / (dt_over_contact_time t_c), particle-steps = N x steps, wall time at
// `particle_steps_per_core_s` (1.5e7 measured for granrt dem, one core) with `parallel_runs`
// runs side by side on the 2 cores.
#include <functional>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/run_options.hpp"

namespace granrt::calibration {

// Defaults from granrt dem runs of the 10 d layer (paper stiffness, R_d = 2, R_rho = 1.5,
// c = 0.5, W = 10 d, L = 8 d): 23 and 24 deg jam (U < 1e-5 m/s by t = 2.5 s), 26 deg reaches
// a plateau U ~ 0.44 m/s at t ~ 4 s (U = 0.36, 0.45, 0.44, 0.43 m/s at t = 3, 4, 5, 6 s):
// hence slopes from 25 deg and t_end 8 s, so the steady window (last half) is t = 4-8 s.
struct SuiteOptions {
  std::vector<double> slopes_deg = {25.0, 26.0, 27.0, 28.0};
  std::vector<double> mixtures = {0.25, 0.5, 0.75};
  std::vector<double> segregation_density_ratios = {1.0, 1.5, 2.0};
  double reference_slope_deg = 25.0;    ///< the study's slope (I_ref of the packing law)
  /// Chute slope of the segregation transients: 26 deg, as 25 deg is within ~1 deg of the
  /// 10 d layer's stopping angle at the paper stiffness (slow, intermittent flow).
  double segregation_slope_deg = 26.0;
  /// Plane-shear cell (dem/shear_lid.hpp): target I (lid speed), imposed pressure, strain.
  /// P = 1000 Pa: the base pressure of a ~20 d layer; k_n / (P d) = 1.2e4 at the paper
  /// stiffness (rigid-grain limit). 20 strain units: steady from ~4 (measured), window = last half.
  std::vector<double> shear_inertial_numbers = {0.01, 0.03, 0.1, 0.3};
  double shear_pressure = 1000.0;       ///< Pa
  /// Strain of a run: shear_strain up to I = 0.1, then x I / 0.1 (at I = 0.3 the mean speed
  /// still grew by 20-28 % over strain 10-20: the collisional layer dilates for longer).
  double shear_strain = 20.0;
  double shear_strain_per_output = 1.0; ///< gammadot tau = 1 for the diffusion fit
  double H = 10, W = 8, L = 8;       ///< d_small (W, L >= 7.05 d for the cell list)
  /// s. 16: at the paper stiffness 6 of the 8 pure-phase chutes still drifted by 6-17 % over
  /// t = 4-8 s (first study suite); their spin-up is slower than at t_c = 3e-4 s.
  double t_end_steady = 16.0;
  double t_end_segregation = 4.0;    ///< s
  /// s; also the displacement lag of the diffusion fit, which needs gammadot tau >= 1
  /// (diffusivity_fit.hpp): gammadot ~ 5-20 1/s in 10 d layers -> 0.25 s.
  double output_interval = 0.25;
  double particle_steps_per_core_s = 1.5e7;  ///< one core, ~500-1000 grains (granrt dem, measured)
  int parallel_runs = 2;
};

struct SuiteRun {
  std::string name;
  std::string purpose;
  std::vector<std::string> overrides;  ///< "key=value", applied to the base case in order
  double particles = 0, steps = 0;
  double core_seconds = 0;             ///< estimated
};

struct SuitePlan {
  std::vector<SuiteRun> runs;
  double particle_steps = 0;
  double wall_seconds = 0;  ///< estimated with parallel_runs side by side
  std::string text() const; ///< table: name, purpose, particles, steps, est. time
  /// One `granrt dem` command line per run (outputs under runs_dir).
  std::string commands(const std::string& case_path, const std::string& runs_dir) const;
};

/// The plan for `base` (overrides validated against the schema: InputError on a bad
/// key or value, e.g. a slope out of range).
SuitePlan plan_calibration_suite(const Case& base, const SuiteOptions& opt = {});

/// The DEM entry point (the lead passes granrt::dem::run_dem).
using DemRunner = std::function<int(const Case&, const RunOptions&)>;

/// Run every planned run into OUT_DIR/<name> (a run whose directory already holds a
/// summary.json without "failed"/"interrupted" is kept: the suite resumes), one at a
/// time, with progress and ETA on stdout, then run_calibrate(all dirs, out, force).
/// OUT_DIR = FILE-runs next to `out`. Returns run_calibrate's code, or 1 if a run was
/// interrupted.
int run_calibration_suite(const std::string& case_path, const std::string& out, bool force, const DemRunner& run_dem,
                          const SuiteOptions& opt = {});

/// `granrt calibrate --suite CASE --out FILE --plan`: the plan table, then one `granrt dem`
/// command line per run into FILE-runs/ (e.g. `... --plan | grep '^granrt' | xargs -P 2 -I{} sh -c {}`);
/// the same --suite command without --plan then keeps those runs and fits.
std::string suite_plan_text(const std::string& case_path, const std::string& out, const SuiteOptions& opt = {});

}  // namespace granrt::calibration
