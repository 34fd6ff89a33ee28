#pragma once
// Transverse convection rolls: streamfunction of the (x, z) flow and its cells (model.md §1, item 3).
//
// Geometry: x across the flow (periodic, width W), z bed-normal from the base (z = 0) to the
// free surface (z = H); u along x and w along z, both at the cell centres of field.hpp.
//
// Streamfunction psi (m^2/s), sign convention
//     u = d psi / dz,   w = - d psi / dx,   psi(x, 0) = 0,
// so psi > 0 at the centre of a counter-clockwise roll in the (x, z) plane drawn with x to the
// right and z up (+x along the base, +z on the right flank), psi < 0 in a clockwise one. The
// vorticity counted positive counter-clockwise is omega = dw/dx - du/dz = -lap psi.
//
// psi is the column integral of u (midpoint rule over each cell, second order):
//     psi(x_i, z_{k+1/2}) = sum_{j <= k} u_ij dz   at the cell tops z_{k+1/2} = (k + 1) dz,
// and psi at the cell centre is the mean of its bottom and top values. This satisfies
// u = dpsi/dz exactly (discretely) and needs no wall condition on u. The second relation
// w = -dpsi/dx holds only as well as the sampled flow is divergence-free, so it is reported:
//     residual = rms(w + dpsi/dx) / rms(|u, w|)    (dpsi/dx: periodic central difference),
// and the flux through a whole column, Q(x) = psi(x, H) = int_0^H u dz, which a divergence-free
// flow with w = 0 at both walls has constant in x (its mean is the net lateral drift, zero for
// pure rolls).
//
// Rolls: the 4-connected regions (periodic in x) of cells of one sign of psi with
// |psi| > neutral_fraction * max|psi| (the near-zero separatrices belong to no roll). A region
// counts as a roll when its extremum exceeds min_strength_fraction * max|psi|; and when
// max|psi| <= absolute_floor_m2_s there are no rolls (zero flow gives zero rolls; the relative
// thresholds alone would turn round-off into rolls). A region that reaches every column of the
// periodic domain has open streamlines (a lateral drift or shear layer, psi = U z for uniform u):
// it is not a roll. (A drift superposed on rolls shifts psi by U z and so the roll boundaries;
// column_flux shows it.)
//
// Per roll:
//   strength_m2_s = psi at the centre (the extremum, refined by a parabola through the
//                   neighbouring cells in x and z): the volume flux per unit length circulating
//                   between the roll centre and its boundary (psi = 0). Signed; its sign is the
//                   sense: +1 counter-clockwise, -1 clockwise.
//   circulation_m2_s = Gamma = integral of omega over the roll's cells = the line integral of the
//                   velocity around the region's boundary (Stokes). Not the same number as the
//                   strength: for psi = A sin(kx) sin(pi z/H) one cell has
//                   Gamma = A (k^2 + pi^2/H^2) (2/k)(2H/pi), strength A. omega uses central
//                   differences, one-sided (second order) in the first/last cell row.
// Adjacent rolls, ordered by centre x (cyclically), alternate (contra-rotate) when every pair of
// neighbours has opposite senses; defined false for fewer than two rolls.
//
// Blocks of columns. The regions are labelled block by block, so that each rank of a distributed
// run labels its own columns and no process needs the whole field; find_rolls is one block, the
// whole grid. A block is whole columns [first, first + columns) with the flow of one halo column on
// each side (the periodic neighbours' columns: psi there for dpsi/dx and the parabola in x, w for
// omega's dw/dx; every other stencil is within a column):
//   1. streamfunction_sums: the block's max|psi| and the residual's two sums over its own cells;
//      max|psi| over all blocks sets the thresholds of every block's labelling;
//   2. label_roll_regions: the regions of the block's own cells (4-connected, periodic in x only
//      when the block is the whole grid), each with its part of a roll's summary (its extremum
//      cell and the refined centre and strength there, its part of the circulation, its cells, the
//      columns it touches), and the region labels of the block's first and last column;
//   3. merge_rolls: cells of one sign on either side of a block boundary (the last block's last
//      column borders the first block's first column) join their regions; each joined region
//      takes the extremum of its parts and the sums of the rest, and the criteria above (strength,
//      open streamlines: the joined region touches all nx columns) select the rolls.
// One block gives find_rolls's result bit for bit (it is find_rolls). Over several blocks the
// circulation and the residual are sums in another order (round-off), and an exact tie of the
// extremum between two blocks goes to the first block.
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

struct Streamfunction {
  Field psi;                        ///< m^2/s at the cell centres
  std::vector<double> column_flux;  ///< Q(x_i) = psi(x_i, H), m^2/s, nx values
  double residual = 0;              ///< rms(w + dpsi/dx) / rms speed (0 for zero flow)
};

/// psi from cell-centred u, w (same grid); see the header comment for the equations.
Streamfunction streamfunction(const Field& u, const Field& w);

/// Vorticity omega = dw/dx - du/dz (1/s, positive counter-clockwise) at the cell centres.
Field vorticity(const Field& u, const Field& w);

struct RollOptions {
  double neutral_fraction = 0.05;       ///< |psi| at or below this x max|psi| is in no roll
  double min_strength_fraction = 0.1;   ///< a region is a roll if its |extremum| exceeds this x max|psi|
  double absolute_floor_m2_s = 1e-300;  ///< max|psi| at or below this: no rolls
};

struct Roll {
  double x_centre_m = 0, z_centre_m = 0;  ///< position of the psi extremum (x in [0, W))
  double strength_m2_s = 0;               ///< signed psi extremum
  int sense = 0;                          ///< +1 counter-clockwise, -1 clockwise
  double circulation_m2_s = 0;            ///< integral of omega over the roll's cells
  int cells = 0;                          ///< number of cells in the region
};

struct RollReport {
  std::vector<Roll> rolls;       ///< ordered by x_centre_m
  bool alternating = false;      ///< cyclic neighbours contra-rotate (false for < 2 rolls)
  double max_strength_m2_s = 0;  ///< max |strength| over the rolls (0 without rolls)
  double residual = 0;           ///< of the streamfunction (see Streamfunction)
  int count() const { return static_cast<int>(rolls.size()); }
};

/// The rolls of the flow (u, w): streamfunction, regions, centres, strengths, senses.
RollReport find_rolls(const Field& u, const Field& w, const RollOptions& opt = {});

/// A report of a selection of rolls: ordered by centre, max |strength|, alternation (as above).
RollReport roll_report(std::vector<Roll> rolls, double residual);

/// The flow of a block of whole columns [first, first + columns) of the periodic grid `whole`: u, w
/// and psi on columns + 2 columns (halo, own columns, halo), index (c + 1) + (columns + 2) k for the
/// whole grid's column first + c, c = -1 and c = columns being the periodic neighbours' columns.
struct BlockFlow {
  Grid whole;
  int first = 0;
  Field u, w, psi;  ///< psi: the column integral of u (as streamfunction), halos included
  int columns() const { return u.grid.nx - 2; }
};

/// The block flow of u, w with halos (columns + 2 columns, see BlockFlow) that are the periodic
/// neighbours' columns; its psi computed. u_halo.grid: columns + 2 columns, the whole grid's nz.
BlockFlow block_flow(const Grid& whole, int first, Field u_halo, Field w_halo);

/// The block of the whole-grid flow u, w: its columns [first, first + columns) and their halos.
BlockFlow block_of(const Field& u, const Field& w, int first, int columns);

/// The sums of psi over a block's own cells that the labelling and the residual need over the grid.
struct StreamfunctionSums {
  double max_abs_psi = 0;  ///< max |psi|
  double misfit = 0;       ///< sum of (w + dpsi/dx)^2
  double speed = 0;        ///< sum of u^2 + w^2
};
StreamfunctionSums streamfunction_sums(const BlockFlow& f);

/// A region of one sign of psi within one block, with its part of the roll's summary.
struct RegionPart {
  Roll roll;         ///< sense; centre and strength at this part's extremum cell; its circulation and cells
  double peak = 0;   ///< sense x psi at the extremum cell (the parts' largest gives the roll's centre)
  int columns = 0;   ///< distinct columns of the block it touches
  int lo = 0, hi = 0;  ///< the first and last of them (an interval: the block is not periodic unless whole)
};

/// A block's regions and the labels (index into `regions`, -1 for no region) of its edge columns.
struct RollBlock {
  int first = 0, columns = 0;
  StreamfunctionSums sums;  ///< of the block's own cells
  std::vector<RegionPart> regions;
  std::vector<int> first_column, last_column;  ///< nz labels each, cell row k at index k
};

/// The regions of a block's own cells; max_abs_psi: over the whole grid (the thresholds); own:
/// streamfunction_sums(f).
RollBlock label_roll_regions(const BlockFlow& f, const StreamfunctionSums& own, double max_abs_psi,
                             const RollOptions& opt = {});

/// The rolls of the blocks that together are the nx columns of the grid (any order), their regions
/// joined across the block boundaries; max|psi| and the residual from the blocks' sums.
RollReport merge_rolls(std::vector<RollBlock> blocks, int nx, const RollOptions& opt = {});

}  // namespace granrt::diag
