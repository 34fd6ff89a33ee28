#pragma once
// The convective flux of large grains: the part of their vertical transport that the transverse
// flow carries (model.md §1, item 3: rolls sustained by segregation against buoyancy). In a
// steady roll state the rolls carry large grains down in the sinking large-rich plumes as fast as
// segregation lifts them, so this flux is the measure of how hard the rolls work, the same for the
// DEM, LAMMPS and the continuum.
//
// Per row k (height z_k), over the periodic x, with the solid fraction phi as weight:
//     F(z_k) = sum_i phi_ik (c_ik - cbar_k) w_ik / sum_i phi_ik,   cbar_k = sum_i phi_ik c_ik / sum_i phi_ik
// (m/s): the flux of the large fraction of the solids relative to the row's mean composition,
// i.e. sum phi (c - cbar)(w - wbar) / sum phi for any wbar, so a mean vertical drift of the row
// (a DEM bed dilating) does not enter. Rows without solids have F = 0. The continuum passes no phi
// (phi = 1: its z is the flow depth, its flow incompressible). Depth-integrated:
//     Q = sum_k F(z_k) dz   (m^2/s);  Q < 0: large grains carried down on balance.
// For c = c0 + a cos(kx) g(z), w = b cos(kx) h(z): F = a b g h / 2 (tests/common/test_convective_flux.cpp).
//
// A window of snapshots (window_mean.hpp): Q of each snapshot, their mean and standard error (the
// grain noise of c and w of one snapshot is uncorrelated with the next one's), and the mean profile.
#include <vector>

#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/window_mean.hpp"

namespace granrt::diag {

struct ConvectiveFlux {
  std::vector<double> profile_m_s;  ///< F(z_k), nz values
  double integral_m2_s = 0;         ///< Q
};

/// F and Q of one snapshot; c, w (and phi if given) on one grid. Throws std::invalid_argument on
/// mismatched grids.
ConvectiveFlux convective_flux(const Field& c, const Field& w, const Field* phi = nullptr);

struct WindowedConvectiveFlux {
  TimeWindow window;
  int snapshots = 0;
  double integral_m2_s = 0, integral_standard_error_m2_s = 0;
  std::vector<double> profile_m_s;  ///< mean over the window
  bool noise_known = false;         ///< at least window.min_snapshots snapshots
};

/// Around t_s from snapshots at times_s (ascending); phi[n] may be null (continuum).
WindowedConvectiveFlux windowed_convective_flux(const std::vector<double>& times_s, const std::vector<const Field*>& c,
                                                const std::vector<const Field*>& w, const std::vector<const Field*>& phi,
                                                double t_s, const NoiseWindow& window);

}  // namespace granrt::diag
