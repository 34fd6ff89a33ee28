#pragma once
// The diagnostics of a recorded state (a row of the continuum's time series) from what each process
// holds of it: its own block of whole columns, the whole grid in one process or with a replicated
// transport, an x-slab in a distributed run (transport/column_slab.hpp). Every diagnostic is the
// shared library's one definition (common/include/granrt/diagnostics/), fed with reduced pieces:
//   sums over the cells, reduced over the ranks: SI (the species' moments), c min/max, the large-grain
//     volume, vrms and the largest transverse speed, the mass-weighted mean downslope speed, the
//     surface density rho_top, the flux balance (its sums along x at every z-face: the profiles F(z))
//   per column, gathered to the output rank (nx values each): the depth average c_bar(x), and from it
//     the lateral rms, the bands and the space-time row; the lid's normal stress, and from it the
//     surface height h(x) and the surface over the bands
//   per region of one sign of psi, gathered to the output rank: the rolls (drivers/slab_rolls.hpp).
//     Each rank labels the regions of its own columns (with one halo column of u, w each side and
//     max|psi| over the ranks) and sends their summaries and the labels of its two edge columns
//     (O(nz + regions) values); the output rank joins the regions across the slab boundaries.
// No diagnostic gathers a whole 2D field.
// In one process (no slab) the same code runs on the whole grid, with the serial order of every sum.
#include <vector>

#include "granrt/continuum/transport/column_slab.hpp"
#include "granrt/continuum/transport/flux_balance.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/free_surface.hpp"
#include "granrt/diagnostics/rolls.hpp"

namespace granrt::continuum {

/// One process's own columns of a recorded state and its flow, all on the block's grid (own columns
/// x nz, the run's dx, dz and H).
struct OwnColumnsState {
  diag::Field c, phi, rho, rho_star, u, w, v, eta;  ///< cells; u, w at the centres; v zero without a base flow
  std::vector<double> top_normal_stress;            ///< sigma_zz at the lid, per own column
  FluxRowSums flux;                                 ///< the flux sums of the own columns
  double large_volume = 0;                          ///< of the own cells (m^2)
  bool has_base_flow = false;
};

struct OutputDiagnostics {
  double si = 0, lateral_rms = 0, vrms = 0, max_speed = 0, mean_downslope_speed = 0;
  double c_min = 0, c_max = 0, large_volume = 0;
  std::vector<double> c_bar;           ///< nx
  std::vector<double> surface_height;  ///< nx, m above the bed
  diag::SurfaceOverBands surface;
  diag::RollReport rolls;
  FluxBalance flux;
};

/// The diagnostics of the state whose own columns are `own`, valid on the output rank
/// (ColumnSlab::kOutputRank; the other ranks get a default value). `slab` null: `own` is the
/// whole grid `g`; else collective over the slab's ranks. g_normal: gravity normal to the bed.
OutputDiagnostics output_diagnostics(const OwnColumnsState& own, const diag::Grid& g, const ColumnSlab* slab,
                                     double g_normal);

}  // namespace granrt::continuum
