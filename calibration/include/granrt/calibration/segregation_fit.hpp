#pragma once
// Segregation velocity laws fitted to DEM segregation transients.
//
// Convention (closures/segregation_velocity.hpp): flux F = w_s c (1 - c); the large grains move
// relative to the mixture (volume-weighted) with
//
//   w_l - w_mix = w_s (1 - c)      and   w_s = w_l - w_small.
//
// Each sample is one layer and one output interval of a mixed DEM run:
// (c, gammadot, p, w_l - w_mix) with w = mean z-displacement / interval of the species
// (drift over the interval, not the instantaneous velocity) and sigma from the
// displacement scatter. The model is the continuum closure itself
// (continuum::SegregationVelocity::w_s, so the file reproduces what was fitted):
//
//   fan :  w_s = gammadot l (C_size ln R_d - C_dens ln R_rho)                    (Fan 2014)
//   duan:  w_s = gammadot l [(C_size ln R_d - C_dens ln R_rho)
//                            + c (C_size_c ln R_d - C_dens_c ln R_rho)]           (Duan 2021)
//   asymmetric: w_s = gammadot l [C_size ln R_d e^{beta_size (c - 1/2)}
//                                 - C_dens ln R_rho e^{beta_dens (c - 1/2)}]   (convex in c)
//   + pressure weakening (Trewhela, Ancey & Gray 2021 form):
//          w_s -> w_s / (1 + p / (C_p rho_p g d_bar))
//     or of the size term alone ("/pressure_size"): the density term wins at depth
//   + inertial-number dependence: w_s -> w_s (I / 0.1)^(-n_I)
//   l = d_small or d_bar.
//   + collective diffusion ("/collective"): the drift also runs down the gradient,
//          w_l - w_small = w_s - kappa_collective gammadot d_bar^2 dc/dz
//     (closures/diffusivity.hpp; docs/calibration.md §15). Only the layer samples carry
//     dc/dz: their drift is a Lagrangian displacement, which holds no Fickian part, so the
//     gradient term is a diffusivity beyond the self-diffusivity, not the self-diffusion
//     counted twice. The fitted kappa_collective is written as diffusion.kappa_collective.
//   + column term ("/column_si"): the drift falls as the whole column separates,
//          w_s -> w_s + C_SI sqrt(g d_small) ln(1 - SI_col)
//     (closures/segregation_velocity.hpp; docs/calibration.md §16), SI_col the run's SI over
//     the sample's interval (the layer samples carry it; the per-cell drift does not).
//   + basal wall term ("/wall"): the rough base expels large grains within ~1-2 d of it,
//          w_s -> w_s + C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small))
//     (closures/segregation_velocity.hpp; docs/calibration.md §19), zeta the sample's height
//     above the base (the layer samples carry it; the per-cell drift does not).
//
// Every candidate (law x weakening x length scale) is fitted by weighted least squares
// and ranked by AICc = n ln(chi2/n) + 2k + 2k(k+1)/(n-k-1). The chosen law: among the
// candidates within kAiccSupport = 2 of the smallest AICc (the data do not distinguish
// them: "substantial support", Burnham & Anderson 2002, Model Selection and Multimodel
// Inference, §2.6) the one with the fewest parameters (then the smaller AICc). C_size
// needs samples with R_d != 1, C_dens samples with R_rho != 1 (else the candidate is
// rejected, naming the missing material). A candidate whose fitted coefficients lie
// outside the ranges of continuum::calibration_entry_specs() (e.g. C_dens < 0) is
// rejected too: the continuum could not use it. Sign change: for the chosen law and each
// material, c* with w_s(c*) = 0 in (0, 1) and its delta-method stderr; and the
// concentration where the binned measured w_s changes sign.
#include <limits>
#include <string>
#include <vector>

#include "granrt/calibration/least_squares.hpp"
#include "granrt/continuum/closures/segregation_velocity.hpp"
#include "granrt/continuum/closures/material.hpp"

namespace granrt::calibration {

/// AICc difference below which two laws count as equally supported.
inline constexpr double kAiccSupport = 2.0;

struct SegregationSample {
  double c = 0;         ///< large-particle concentration of the layer
  double gammadot = 0;  ///< |shear rate|, 1/s
  double p = 0;         ///< mixture pressure, Pa
  double w_rel = 0;     ///< w_l - w_mix = (1 - c)(w_l - w_small), m/s
  double w_err = 0;     ///< standard error of w_rel, m/s
  /// dc/dz at the sample (1/m); NaN where the sample carries none (the per-cell drift)
  double dc_dz = std::numeric_limits<double>::quiet_NaN();
  /// The column's segregation index over the sample's interval; NaN where the sample carries none
  double column_si = std::numeric_limits<double>::quiet_NaN();
  /// The sample's height above the base (m; the continuum's solid-volume coordinate); NaN where
  /// the sample carries none (the per-cell drift)
  double height_above_base = std::numeric_limits<double>::quiet_NaN();
  continuum::Material material;  ///< R_d, R_rho, d, rho_s, g of the run
  std::string origin;
};

struct SegregationCandidate {
  continuum::SegregationLaw law = continuum::SegregationLaw::fan;
  continuum::SegregationLength length = continuum::SegregationLength::d_small;
  bool pressure_weakening = false;
  bool inertial_dependence = false;
  bool weaken_size_only = false;  ///< with pressure_weakening: the size term alone ("/pressure_size")
  bool collective = false;        ///< a gradient (collective-diffusion) term in the drift ("/collective")
  bool column_si = false;         ///< the column term C_SI sqrt(g d_small) ln(1 - SI_col) ("/column_si")
  bool column_si_rho = false;     ///< with column_si: its strength C_SI + C_SI_rho ln R_rho ("/column_si_rho")
  bool wall = false;              ///< the basal wall term C_wall sqrt(g d_small) exp(-zeta / (l_wall d_small)) ("/wall")
  std::string label() const;  ///< e.g. "duan/d_bar/pressure", "asymmetric/d_small/pressure/inertial/column_si"
};

struct SegregationCandidateFit {
  SegregationCandidate candidate;
  bool ok = false;
  std::string rejected;  ///< reason when !ok
  FitResult fit;         ///< parameters C_size, C_dens [, C_size_c, C_dens_c | beta_size, beta_dens] [, C_p] [, n_I]
  continuum::SegregationVelocity closure() const;  ///< the fitted closure
  double kappa_collective() const;                 ///< the fitted collective diffusivity (0 without "/collective")
  /// The sample's drift w_l - w_mix less the fitted gradient term: what w_s (1 - c) should match.
  double segregation_part(const SegregationSample& a) const;
};

struct SignChange {
  double size_ratio = 1, density_ratio = 1;
  bool predicted = false;        ///< the chosen law has w_s = 0 at some c in (0, 1)
  double c_star = 0, c_star_err = 0;
  bool measured = false;         ///< the binned measured w_s changes sign
  double c_measured = 0;
};

struct SegregationFit {
  std::vector<SegregationCandidateFit> candidates;  ///< every candidate, fitted or rejected
  int best = -1;                                    ///< index of the chosen law (see above)
  std::vector<SignChange> sign_changes;             ///< per material
  const SegregationCandidateFit& chosen() const { return candidates.at(static_cast<size_t>(best)); }
};

/// The 36 candidates (3 laws x length scale x {no, both-term, size-term} pressure weakening x
/// inertial dependence); with `collective` each also with the gradient term (x2), with
/// `column_si` each also with the column term, of one strength or of a strength
/// C_SI + C_SI_rho ln R_rho (x3). Both are opt-in: the gradient term because on the DEM columns
/// AICc chooses it while the columns it predicts are no better (docs/calibration.md
/// §15), the column term because it needs the column's SI at every sample (§16).
/// With `wall` each also with the basal wall term (x2; opt-in, it needs the samples' heights).
std::vector<SegregationCandidate> all_segregation_candidates(bool collective = false, bool column_si = false,
                                                             bool wall = false);

/// Fit the candidates; FitRejected if every one is rejected (reasons joined).
SegregationFit fit_segregation(const std::vector<SegregationSample>& samples,
                               const std::vector<SegregationCandidate>& candidates = all_segregation_candidates(),
                               const LeastSquaresOptions& opt = {});

}  // namespace granrt::calibration
