#pragma once
// Maps a coarse-grained particle state (c, phi on the lab-frame x–z grid of a DEM or LAMMPS run)
// onto a flow-depth grid (the continuum's, 0 <= z <= H, no voids), conserving every column's
// grains.
//
// A DEM bed is dilated, its packing varies with c and it has a rough base and a free surface
// with air above: the cell heights of the two grids do not correspond. What does correspond is
// the amount of grains below a point. Column by column, the target height fraction
// zeta = z / H is mapped to the source height holding the fraction zeta of the column's solid
// volume:
//     S(z) = int_0^z phi dz',   L(z) = int_0^z phi c dz'   (solid and large-grain volume below z)
//     c_target(zeta0..zeta1) = [L(S^-1(zeta1 S_tot)) - L(S^-1(zeta0 S_tot))] / ((zeta1 - zeta0) S_tot)
// with phi and phi c constant within a source cell (S and L piecewise linear), so the large-grain
// volume of each source column is carried exactly. Across x the source columns are remapped onto
// the target columns by their overlap lengths (both grids periodic over the same width W),
// weighted by the columns' solid volumes:
//     c_target(i, k) = sum_j o_ij S_j c_j(k) / sum_j o_ij S_j
// The target's columns all have the depth H while the source's hold different amounts of grains,
// so the bed's total large-grain fraction is carried only to the order of that difference; the
// residual is spread over the mixed cells in proportion to c (1 - c), which makes the target's
// mean equal the source's sum(phi c) / sum(phi) to round-off (pure cells stay pure). The target is
// a solid-volume fraction per cell of a bed of uniform grain content: the continuum's own
// packing phi(c) is not imposed (the continuum's z is a solid-volume coordinate to that order).
//
// Used to start a continuum run from a DEM state (initial.kind = "fields", docs/inputs.md) and
// by the closure column test that restarts the continuum column from the DEM's layers.
#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

/// c and phi on the same source grid (phi >= 0; c in [0, 1] where phi > 0). `target` gives the
/// grid to map onto (its W must equal the source's). Throws std::invalid_argument on a column
/// without grains or on mismatched grids.
Field map_by_solid_volume(const Field& c, const Field& phi, const Grid& target);

/// The inverse direction: a field f given on a flow-depth grid (0 <= z <= H, no voids) sampled
/// at the cell centres of the source grid of phi (a DEM or LAMMPS run's lab-frame grid), each
/// source cell at the solid-volume height fraction of its centre,
///     zeta(i, k) = [S(z_k - dz/2) + phi(i, k) dz / 2] / S_tot(i),
/// the same correspondence map_by_solid_volume uses. Linear in zeta between f's cell centres
/// zeta_m = (m + 1/2) / nz_f, with f = f_bottom at zeta = 0 and f_top at zeta = 1 (e.g. 0 and 0
/// for a streamfunction of walls that no flow crosses; NaN: f's nearest cell value, e.g. the
/// tangential velocity at a free-slip top); periodic linear in x between f's
/// cell centres. Cells above the bed (zeta = 1) get f_top. Throws std::invalid_argument on
/// a column without grains or grids of different widths.
Field sample_by_solid_height(const Field& f, const Field& phi, double f_bottom, double f_top);

/// Total large-grain fraction of the solids of a (c, phi) state: sum phi c / sum phi.
double solid_large_fraction(const Field& c, const Field& phi);

}  // namespace granrt::diag
