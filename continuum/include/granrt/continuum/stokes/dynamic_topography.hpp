#pragma once
// Surface deflection (dynamic topography) of the flat-lid transverse flow.
//
// The Stokes solve holds the top flat (w = 0). The normal stress the lid has to supply,
//     sigma_zz = -p + 2 eta dw/dz   at z = H,
// is what a free surface would have to carry by its own weight instead. Force balance on the lid:
// the fluid pushes on it with -sigma_zz per unit area (upwards if sigma_zz < 0, e.g. above a rising
// plume); a free surface rises until the extra column weight rho g cos(theta) h balances it, so
//     h(x) = -(sigma_zz(x) - <sigma_zz>) / (rho_top g cos(theta)),
// with the mean removed because the deflection conserves volume. Sign: h > 0 is a bulge (surface up),
// h < 0 a dip. The brief expects dips over large-particle (dense, sinking) bands.
// Discretisation: sigma_zz is second order at the cell centres of the two top rows (pressure and
// the centred dw/dz); it is extrapolated linearly to z = H (1.5 s_top - 0.5 s_below), second order.
// sigma_zz is continuous across horizontal layering, so the extrapolation holds for layered viscosity.
#include <vector>

#include "granrt/continuum/stokes/stokes_flow.hpp"

namespace granrt::continuum {

/// sigma_zz at z = H at each cell-centre x (size nx). Column by column: a flow of a block of
/// columns (one rank's own, in a distributed run) gives that block's values.
std::vector<double> top_normal_stress(const StokesFlow& flow, const std::vector<double>& eta_centre);

/// h(x) from sigma_zz at z = H along the whole width (the mean is removed over all of it).
std::vector<double> topography_of_normal_stress(std::vector<double> sigma_zz, double rho_top, double g_cos_theta);

/// h(x) at cell-centre x (size nx), positive upward. rho_top: bulk density at the surface;
/// g_cos_theta: gravity normal to the incline. Throws RunError for non-positive rho_top * g_cos_theta.
std::vector<double> dynamic_topography(const StokesFlow& flow, const std::vector<double>& eta_centre, double rho_top,
                                       double g_cos_theta);

}  // namespace granrt::continuum
