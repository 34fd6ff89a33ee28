#pragma once
// Frozen-time linear stability of the evolving base column (model.md §5), the computation
// behind `granrt stability` and `granrt map --method linear`.
//
// 1. Base column c0(z, t) (base_state.hpp) evolved from the case's initial condition to the
//    frozen times t_j = j t_end / (n_times - 1), j = 0..n_times-1 (t_0 = 0 only if n_times = 1).
// 2. At each t_j: profiles on the Chebyshev grid (frozen_profiles.hpp), the perturbation operator
//    (perturbation_operator.hpp) and sigma(k) with its maximum sigma_max(t_j), k_max(t_j)
//    (dispersion.hpp); the leading eigenfunctions at k_max on request. Once the column is steady
//    (max |c0(t_j) - c0(t_{j-1})| < stability.steady_tolerance) the last result is reused for the
//    remaining frozen times and the integration stops.
// 3. Onset estimate. A perturbation seeded at amplitude A_noise (stability.noise_amplitude) that
//    follows the fastest mode grows as A(t) = A_noise exp(G(t)),
//        G(t) = int_0^t sigma_max(t') dt'      (accumulation = "signed")
//        G(t) = int_0^t max(sigma_max, 0) dt'  (accumulation = "positive")
//    with sigma_max linear between frozen times (G piecewise quadratic, inverted exactly). The
//    predicted onset is the first t <= t_end with A(t) = A_onset (diagnostics.onset_threshold),
//    i.e. G(t) = ln(A_onset / A_noise): the same threshold on the lateral rms of c_bar that defines
//    onset for the DEM and the continuum. With n_times = 1 the base state at t = 0 is taken as
//    steady (G = sigma_max(0) t). Because the fastest k changes with time, following the envelope
//    sigma_max over-estimates the growth of any single mode: the estimate is an earliest onset.
//    Frozen-time analysis of an evolving base state is itself an approximation (valid while
//    sigma_max >> |d ln c0 / dt|); compare with the nonlinear run's early growth.
//    The frozen-time interval holding the onset is then refined with stability.onset_refine extra
//    frozen times (the column re-integrated from its stored state) and the onset recomputed.
//    wavelength_over_H = lambda_max(t)/H interpolated at the onset time.
// Cost: n_times x (n_k + refinement) eigenvalue solves of size ~N, plus the 1D base column.
#include <functional>
#include <optional>
#include <vector>

#include "granrt/continuum/stability/dispersion.hpp"
#include "granrt/continuum/stability/frozen_profiles.hpp"
#include "granrt/continuum/stability/perturbation_operator.hpp"

namespace granrt {
class Case;
}

namespace granrt::continuum::stability {

struct StabilitySettings {
  FreezeOptions freeze;
  DispersionSettings dispersion;
  int n_times = 40;
  int base_nz = 200;
  double t_end = 60;            ///< s (run.t_end)
  double noise_amplitude = 1e-3;
  double onset_threshold = 0.1;
  bool accumulate_positive = false;
  double steady_tolerance = 1e-5;  ///< max |c0(t_j) - c0(t_{j-1})| below which the column is steady
  int onset_refine = 4;            ///< extra frozen times inserted in the interval holding the onset
  /// Full-resolution settings of `granrt stability` (stability.n_cheb, n_k, n_times, base_nz).
  static StabilitySettings from_case(const Case& c);
  /// Cheaper per-point settings of `granrt map` (stability.map_n_cheb, map_n_k, map_n_times, map_base_nz,
  /// map_k_tolerance, map_steady_tolerance).
  static StabilitySettings for_map(const Case& c);
  /// InputError for an invalid combination (wavelength range, thresholds).
  void validate() const;
};

/// Output profiles of one frozen time on a uniform z grid (for files and figures).
struct ProfileSamples {
  std::vector<double> c, rho, eta, gammadot;                  ///< base state
  std::vector<double> c_re, c_im, psi_re, psi_im, w_re, w_im; ///< leading mode at k_max (empty if not kept)
};

struct FrozenTimeResult {
  double t = 0;
  double si = 0;
  Dispersion dispersion;
  bool cheb_mapped = false;
  std::optional<Mode> mode;     ///< leading mode at k_max (if eigenfunctions were requested)
  ProfileSamples samples;
};

struct StabilityResult {
  std::vector<FrozenTimeResult> times;
  std::vector<double> accumulated;      ///< G(t_j)
  std::vector<double> z_samples;        ///< uniform output grid (m)
  bool linearly_unstable = false;       ///< sigma_max > 0 at some frozen time
  bool unstable = false;                ///< predicted onset within t_end
  std::optional<double> onset_time_s;
  std::optional<double> wavelength_over_H;  ///< at the predicted onset
  double growth_rate_max = 0;           ///< max_t sigma_max, 1/s
  double t_growth_rate_max = 0;         ///< s
  double wavelength_at_max_growth_over_H = 0;
  bool interrupted = false;
  double base_volume_drift = 0;         ///< relative change of int c0 dz (conservation check)
};

struct AnalysisOptions {
  bool eigenfunctions = false;          ///< keep leading modes and profile samples
  int n_samples = 201;                  ///< uniform z samples of the output profiles
  /// Called after each frozen time (index, count, result so far); return false to stop (interrupt).
  std::function<bool(size_t, size_t, const FrozenTimeResult&)> on_time;
};

/// The whole analysis. InputError for bad input (before any work), RunError on failure.
StabilityResult analyse_stability(const Case& c, const StabilitySettings& s, const AnalysisOptions& opt = {});

/// Onset from sigma_max at frozen times (exposed for tests): first t <= t_end with G(t) = target.
std::optional<double> onset_from_growth(const std::vector<double>& t, const std::vector<double>& sigma, double t_end,
                                        double target, bool positive_only, std::vector<double>* G = nullptr);

}  // namespace granrt::continuum::stability
