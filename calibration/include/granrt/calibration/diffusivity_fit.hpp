#pragma once
// Shear-induced diffusivity D = kappa gammadot d_bar^2 (issue 5, item 4).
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
// Statistics of a layer's variance from n particles: the DEM gives the population
// variance msd - mean^2, whose expectation is (n - 1)/n of the true one, so
// var n / (n - 1) is fitted; its Gaussian standard error is sqrt(2 / (n - 1)) times the
// TRUE variance. Weighting with the measured variance would favour the samples that
// came out low (a bias of ~2/(n - 1)); the weights are therefore taken from the model
// (iteratively reweighted: sigma_i = model_i sqrt(2 / (n_i - 1)), 4 passes).
//
// msd_growth_rate(): the same fit for one mean-square-displacement curve MSD(tau):
// MSD = 2 D tau + b over the window, D and its stderr.
#include <string>
#include <vector>

#include "granrt/calibration/least_squares.hpp"

namespace granrt::calibration {

struct DisplacementSample {
  double lag = 0;        ///< tau, s
  double variance = 0;   ///< population variance msd - mean^2 of the displacements over tau, m^2
  double count = 0;      ///< particles n in the sample (>= 3)
  double gammadot = 0;   ///< |shear rate|, 1/s
  double d_bar = 0;      ///< mixture diameter, m
  std::string origin;
};

enum class OffsetMode { automatic, never, always };

struct KappaFit {
  std::string direction;        ///< "x" or "z"
  FitResult fit;                ///< kappa [, b]
  double min_strain = 0, max_strain = 0;  ///< range of gammadot tau covered
  int distinct_lags = 0;
};

/// Fit kappa for one direction. FitRejected: < 3 samples, no shear, one lag with mode always.
KappaFit fit_kappa(const std::string& direction, const std::vector<DisplacementSample>& samples,
                   OffsetMode offset = OffsetMode::automatic, const LeastSquaresOptions& opt = {});

/// D (m^2/s) from MSD(tau) over a window: MSD = 2 D tau + b; names "D", "b".
FitResult msd_growth_rate(const std::vector<double>& lag, const std::vector<double>& msd,
                          const std::vector<double>& msd_err, const LeastSquaresOptions& opt = {});

}  // namespace granrt::calibration
