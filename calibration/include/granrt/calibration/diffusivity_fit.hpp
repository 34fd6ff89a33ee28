#pragma once
// Shear-induced diffusivity D = kappa gammadot d_bar^2.
//
// The spreading of displacements over a lag tau (short windows, away from boundaries)
// grows diffusively, var(tau) = <dx^2> - <dx>^2 = 2 D tau, once tau gammadot >~ 1 (shorter
// lags are ballistic). Each sample is one layer x one lag: the variance var of the x (or
// z) displacements of the layer's particles over tau (the drift <dx> removed), with the
// local |gammadot| and d_bar. Dimensionless form, fitted by weighted least squares:
//
//   y = var / d_bar^2 = kappa X (+ b),    X = 2 |gammadot| tau
//
// kappa_x and kappa_z are fitted separately. The offset b (ballistic start) is fitted
// only when the samples hold at least two distinct lags (fit_offset = auto); with a
// single lag (the DEM layer statistics give one lag: the output interval) b = 0 and the
// smallest gammadot tau is reported so the diffusive regime can be judged.
// Statistics of a layer's variance: each sample carries the unbiased variance and its
// degrees of freedom nu (n - 1 for one group of n particles; n - 2 for the two species
// pooled, each about its own mean, so that the segregation drift between the species
// does not count as spreading). Its Gaussian standard error is sqrt(2 / nu) times the
// TRUE variance. Weighting with the measured variance would favour the samples that
// came out low (a bias of ~2/nu); the weights are therefore taken from the model
// (iteratively reweighted: sigma_i = model_i sqrt(2 / nu_i), 4 passes).
//
// Ballistic samples are dropped: only samples with gammadot tau >= min_strain (default 1:
// in dense sheared flows the velocity fluctuations decorrelate after a strain of order
// one, and the MSD turns from ~tau^2 to ~tau there) enter the fit. If none is left the
// fit is rejected, naming the strain range and the output interval that would be
// needed. (Measured in a granrt dem run, H = 10 d at 25 deg, output every 0.05 s:
// gammadot tau = 0.07-0.26, ballistic, and kappa came out 0.02-0.03 with chi2/dof ~ 4.)
//
// msd_growth_rate(): the same fit for one mean-square-displacement curve MSD(tau):
// MSD = 2 D tau + b over the window, D and its stderr.
#include <string>
#include <vector>

#include "granrt/calibration/least_squares.hpp"

namespace granrt::calibration {

struct DisplacementSample {
  double lag = 0;        ///< tau, s
  double variance = 0;   ///< unbiased variance of the displacements over tau (drift removed), m^2
  double dof = 0;        ///< its degrees of freedom nu (>= 2)
  double gammadot = 0;   ///< |shear rate|, 1/s
  double d_bar = 0;      ///< mixture diameter, m
  std::string origin;
  double c = -1;         ///< large-grain fraction of the sample (-1: not recorded)
};

enum class OffsetMode { automatic, never, always };

struct KappaFit {
  std::string direction;        ///< "x" or "z"
  FitResult fit;                ///< kappa [, b]
  double min_strain = 0, max_strain = 0;  ///< range of gammadot tau of the samples used
  int distinct_lags = 0;
  int dropped_ballistic = 0;    ///< samples with gammadot tau < min_strain
};

/// Fit kappa for one direction. FitRejected: < 3 samples, no shear, every sample
/// ballistic, one lag with mode always.
KappaFit fit_kappa(const std::string& direction, const std::vector<DisplacementSample>& samples,
                   OffsetMode offset = OffsetMode::automatic, const LeastSquaresOptions& opt = {},
                   double min_strain = 1.0);

/// kappa by c bin: per bin of width `width`, sum var / sum (2 gammadot tau d_bar^2) over the
/// samples with a recorded c and gammadot tau >= min_strain (the pooled ratio, not a fit), and the
/// samples' degrees of freedom. Bins without samples are left out.
struct KappaBin {
  double c_lo = 0, c_hi = 0, kappa = 0, dof = 0;
};
std::vector<KappaBin> kappa_by_c(const std::vector<DisplacementSample>& samples, double width = 0.1, double min_strain = 1.0);

/// D (m^2/s) from MSD(tau) over a window: MSD = 2 D tau + b; names "D", "b".
FitResult msd_growth_rate(const std::vector<double>& lag, const std::vector<double>& msd,
                          const std::vector<double>& msd_err, const LeastSquaresOptions& opt = {});

}  // namespace granrt::calibration
