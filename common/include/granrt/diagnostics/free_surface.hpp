#pragma once
// The free surface over the bands (model.md §1, phenomenon 3: "the free surface dips over
// large-particle bands"), measured the same way for every run.
//
// Surface height h(x) (m above the bed reference plane z = 0):
//   DEM, LAMMPS: from the y-averaged coarse-grained solid fraction phi(x, z) of the column at x,
//     the height where phi falls through half its bulk value phi_b(x), searching down from the
//     top of the field grid and interpolating linearly between cell centres. phi_b(x) is the mean
//     of phi over the cells whose centres lie in [H/4, 3H/4] of the nominal depth H (clear of the
//     rough base and of the surface). A Gaussian kernel (coarse_grain.hpp) conserves mass and is
//     symmetric, so on a sharp top of a packed bed the half-value crossing is the top itself; the
//     measured surface therefore contains both the flow's dynamic deflection and any difference
//     in packing between large- and small-rich columns.
//   Continuum: h(x) = H + the dynamic topography of the flat lid (continuum/stokes/dynamic_topography.hpp);
//     the continuum has no packing contribution (its lid is flat and its volume fixed).
//
// Surface over bands, from h(x) and the depth-averaged concentration c_bar(x) (same x cells):
//   rms          sqrt(<(h - <h>)^2>)                                   (m)
//   correlation  cov(h, c_bar) / (sd(h) sd(c_bar))                     (-)
//   slope        cov(h, c_bar) / var(c_bar)                            (m per unit c_bar)
//   band dip     <h>_{c_bar > <c_bar>} - <h>_{c_bar <= <c_bar>}         (m)
// A negative band dip (and correlation) is a surface that dips over the large-rich bands. For
// h = h0 - s (c_bar - <c_bar>) with c_bar = <c_bar> + a sin(2 pi m x / W): slope -s,
// correlation -1, band dip -4 s a / pi.
//
// A window of snapshots (window_mean.hpp): mean and standard error over the snapshots in the
// window of the per-snapshot band dip and correlation (a DEM surface is grain-rough: the scatter
// between snapshots is its noise).
#include <vector>

#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/window_mean.hpp"

namespace granrt::diag {

/// h(x) (size nx, m) from phi(x, z); `H_nominal`: the flow depth (m). Empty when some column has
/// no surface to find: its bulk phi is not positive, or it is solid up to the top of the grid (the
/// grid does not hold the flow).
std::vector<double> free_surface_height(const Field& phi, double H_nominal);

struct SurfaceOverBands {
  bool defined = false;  ///< false when h or c_bar is uniform (or the sizes differ): nothing to correlate
  double rms_m = 0;      ///< also when not defined (0 only for fewer than 2 points or different sizes)
  double correlation = 0;
  double slope_m = 0;
  double band_dip_m = 0;
};

SurfaceOverBands surface_over_bands(const std::vector<double>& h, const std::vector<double>& c_bar);

struct WindowedSurface {
  TimeWindow window;
  int snapshots = 0;  ///< snapshots in the window whose surface over bands is defined
  double band_dip_m = 0, band_dip_standard_error_m = 0;
  double correlation = 0, correlation_standard_error = 0;
  double rms_m = 0;
  bool noise_known = false;  ///< at least window.min_snapshots defined snapshots
};

/// The surface over bands around `t_s` from snapshots at `times_s` (ascending) with heights
/// `h[k]` and depth averages `c_bar[k]`.
WindowedSurface windowed_surface(const std::vector<double>& times_s, const std::vector<std::vector<double>>& h,
                                 const std::vector<std::vector<double>>& c_bar, double t_s, const NoiseWindow& window);

}  // namespace granrt::diag
