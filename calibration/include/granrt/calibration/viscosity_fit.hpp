#pragma once
// Effective viscosity of the transverse flow from a weak transverse forcing.
//
// The continuum's Stokes problem uses eta_t = factor * eta_secant, eta_secant = mu(I) p / gammadot
// (closures/transverse_viscosity.hpp). `factor` is what this fit measures. A steady DEM chute
// flow is given a small body acceleration across the slope (dem.transverse_forcing = A, m/s^2):
//
//   a_x(z) = A sin(pi/2 min(z / H, 1))          (H = the flow depth geometry.H;
//                                                 granrt/transverse_forcing.hpp)
//
// zero at the base, largest at the free surface. Averaged over x and y (periodic box) the
// steady x-momentum balance is d tau_xz / dz = -rho(z) a_x(z) with tau_xz = 0 at the free
// surface, so the transverse shear stress is known exactly from the mass above:
//
//   tau_xz(z) = int_z^top rho(z') a_x(z') dz',   rho = phi_small rho_small + phi_large rho_large
//
// and the transverse shear rate gammadot_x = d<v_x>/dz is measured. Per core layer (steady
// window, block-averaged means and standard errors, dem_run_samples.hpp):
//
//   eta_x      = tau_xz / gammadot_x          the viscosity a transverse shear really sees (Pa s)
//   eta_secant = tau_yz / gammadot_y          mu(I) p / gammadot of the downslope flow (Pa s)
//   ratio      = eta_x / eta_secant
//
// factor: gammadot_x = X / factor with X = tau_xz / eta_secant, fitted through the origin by
// weighted least squares (errors of gammadot_x and of eta_secant; a weighted mean of the
// ratios would be biased low, their errors grow with the ratio), standard error scaled by
// sqrt(chi2/dof) when the scatter exceeds the errors. Theory (a mu(I) fluid, tensorial form):
// a weak shear perpendicular to the main shear leaves |gammadot| unchanged to first order
// and sees the secant viscosity, factor = 1; a parallel one would see the tangent viscosity
// d tau / d gammadot < secant. So factor != 1 measures how far DEM grains depart from the
// tensorial mu(I) law (anisotropy, non-locality).
//
// Rejected (FitRejected): fewer than 3 usable layers, a layer where gammadot_x does not have
// the sign of the forcing (the response is lost in the noise: raise A or average longer),
// non-finite values.
#include <string>
#include <vector>

#include "granrt/calibration/dem_run_samples.hpp"

namespace granrt::calibration {

struct ViscositySample {
  double z = 0;               ///< layer centre, m
  double tau_xz = 0;          ///< Pa
  double gammadot_x = 0, gammadot_x_err = 0;  ///< 1/s
  double eta_x = 0;           ///< Pa s
  double eta_secant = 0;      ///< Pa s
  double eta_secant_rel_err = 0;  ///< relative standard error of eta_secant (tau_yz and gammadot_y)
  double ratio = 0, ratio_err = 0;
  std::string origin;
};

struct ViscosityFit {
  double factor = 0, factor_err = 0;
  double chi2_dof = 0;
  size_t n = 0;
  double z_min = 0, z_max = 0;     ///< range of the layers used, m
  double eta_min = 0, eta_max = 0; ///< range of eta_secant covered, Pa s
  std::vector<ViscositySample> samples;
};

/// Samples of one steady forced run (core layers of `s`; A = the run's amplitude, m/s^2).
/// InputError if the run has no forcing (A = 0).
std::vector<ViscositySample> viscosity_samples(const DemRunData& run, const RunSamples& s, double A);

/// The factor (see above). FitRejected: < 3 samples, a wrong-sign response, non-finite.
ViscosityFit fit_viscosity_factor(const std::vector<ViscositySample>& samples);

}  // namespace granrt::calibration
