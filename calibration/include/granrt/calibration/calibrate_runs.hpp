#pragma once
// `granrt calibrate RUN_DIR... --out FILE.toml`: DEM run directories -> calibration file.
//
//   1. Read every run (dem_run_samples.hpp): missing files or /layers datasets, a flow
//      that stopped or never became steady, no core layer -> InputError naming the run
//      and the reason; nothing is written.
//   2. Fit (each fit rejected -> FitRejected, nothing written):
//        mu(I)          rheology_fit.hpp      -> rheology.mu_s, mu_2, I_0
//        phi(I, c)      rheology_fit.hpp      (reported in [fit]; groups with too few points noted)
//        phi(c, I)      packing_fit.hpp       -> packing.phi_small, phi_large, mix_excess at
//                       I_ref = I(tan reference_slope_deg) of the fitted mu(I)
//        kappa_x, kappa_z diffusivity_fit.hpp -> diffusion.kappa_x, kappa_z
//        segregation    segregation_fit.hpp   -> [segregation] law, length_scale,
//                       pressure_weakening and C_size, C_dens (+ C_size_c, C_dens_c, C_p)
//      Not measured here (kept from calibration/default.toml with its source and a note):
//      viscosity.factor (needs the transverse-forcing runs) and
//      viscosity.surface_layer (a regularisation choice).
//   3. Write FILE.toml (calibration_writer.hpp: validated, atomic), then FILE-figures/:
//      fits.json (the data with error bars and the fitted curves) and the PNGs of
//      scripts/plot_calibration.py (if /usr/bin/python3 has matplotlib).
//
// Single-species runs (R_d = R_rho = 1) count as the pure large phase (c = 1) when
// their diameter equals d_l of a mixture run of the set, otherwise as the pure small
// phase (c = 0).
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "granrt/calibration/calibration_writer.hpp"
#include "granrt/calibration/cell_drift_samples.hpp"
#include "granrt/calibration/dem_run_samples.hpp"
#include "granrt/calibration/diffusivity_fit.hpp"
#include "granrt/calibration/packing_fit.hpp"
#include "granrt/calibration/rheology_fit.hpp"
#include "granrt/calibration/segregation_fit.hpp"
#include "granrt/calibration/viscosity_fit.hpp"
#include "granrt/json.hpp"

namespace granrt::calibration {

struct CalibrationOptions {
  SampleOptions samples;
  LeastSquaresOptions lsq;
  std::string name = "dem";  ///< calibration name (default: the output file stem)
  /// Slope of the flows the continuum will model: the packing is written at
  /// I_ref = I(tan theta_ref) of the fitted mu(I) (the study's 23 deg).
  double reference_slope_deg = 23.0;
  /// Closures fitted from the runs: "rheology" (mu(I) and the packing phi(c) at I_ref),
  /// "diffusion" (kappa_x, kappa_z), "segregation" (law and coefficients). The others are
  /// copied, with their value, stderr and provenance, from `base` (so that closures measured in
  /// segregating columns can replace the segregation and diffusion of a calibration whose
  /// rheology came from chutes and shear cells).
  std::set<std::string> fit = {"rheology", "diffusion", "segregation"};
  std::string base;  ///< calibration ("default", "study" or a path) for the closures not fitted
  /// A segregation law label (e.g. "fan/d_bar/inertial") to write instead of the AICc choice,
  /// to evaluate an alternative; the [fit] table still lists every candidate's AICc.
  std::string segregation_law;
  /// Only the outputs at t <= until_s of every run (dem_run_samples.hpp up_to): the closures
  /// measured in an instability run before its bands form. Infinite: every output.
  double until_s = std::numeric_limits<double>::infinity();
  /// Where the segregation samples come from: false, the layer history (dem_run_samples.hpp);
  /// true, the per-cell species drift of the field snapshots at from_s <= t <= until_s
  /// (cell_drift_samples.hpp: valid after the onset too), and then the diffusion samples from
  /// the per-cell displacement variance of the same snapshots (cell_diffusion_samples).
  bool segregation_from_cells = false;
  double from_s = 0;
  /// Also the segregation laws with a collective-diffusion (gradient) term in the layer drift
  /// (all_segregation_candidates(true); the fitted kappa_collective goes to the diffusion section).
  bool collective_candidates = false;
  bool column_si_candidates = false;  ///< also the laws with the column term (segregation_fit.hpp)
  bool wall_candidates = false;       ///< also the laws with the basal wall term (segregation_fit.hpp)
};

/// Parse the --fit list ("segregation,diffusion"): InputError naming an unknown closure.
std::set<std::string> parse_fit_list(const std::string& list);

struct CalibrationReport {
  std::vector<RunSamples> runs;
  std::vector<RheologyPoint> rheology;
  std::vector<PackingPoint> packing;
  std::vector<DisplacementSample> disp_x, disp_z;
  std::vector<SegregationSample> segregation;
  MuOfIFit mu_of_i;
  std::vector<PhiOfIGroup> phi_of_i;
  PackingFit packing_fit;
  double I_ref = 0;  ///< inertial number at which the packing is written
  std::string notes_I_ref;  ///< how I_ref was chosen
  KappaFit kappa_x, kappa_z;
  SegregationFit segregation_fit;
  std::vector<ViscositySample> viscosity;  ///< core layers of the transversely forced runs
  std::optional<ViscosityFit> viscosity_fit;  ///< when forced runs were given
  CalibrationResults results;
  CalibrationProvenance provenance;
  std::vector<std::string> notes;
  std::set<std::string> fitted;  ///< the closures fitted here (CalibrationOptions::fit)
  /// Data and fitted curves for the plots (FILE-figures/fits.json).
  Json figures_json() const;
  /// Human-readable summary (printed by run_calibrate).
  std::string text() const;
};

/// Steps 1-2 (no file written). Throws InputError / FitRejected.
CalibrationReport calibrate_runs(const std::vector<std::string>& dirs, const CalibrationOptions& opt = {});

/// Steps 1-3. Returns 0 on success. InputError when `dirs` is empty, when `out` exists
/// and !force, or from steps 1-2 (nothing written); RunError on I/O failure.
int run_calibrate(const std::vector<std::string>& dirs, const std::string& out, bool force);
/// The same with options (the suite sets samples.unsteady_segregation_only: one of 29 runs
/// that did not settle must not waste the other 28; the excluded runs are listed in the notes).
int run_calibrate(const std::vector<std::string>& dirs, const std::string& out, bool force, CalibrationOptions opt);

/// Run scripts/plot_calibration.py on FIG_DIR (holding fits.json). False (reason on
/// stderr) when python3/matplotlib or the script is missing.
bool plot_calibration(const std::string& fig_dir);

}  // namespace granrt::calibration
