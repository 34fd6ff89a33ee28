// The rolls of a distributed flow from each rank's own columns (drivers/slab_rolls.hpp).
#include "granrt/continuum/drivers/slab_rolls.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

#include "granrt/diagnostics/roll_block_record.hpp"

namespace granrt::continuum {

diag::RollReport slab_rolls(const diag::Field& u, const diag::Field& w, const ColumnSlab& slab,
                            const diag::RollOptions& opt) {
  const diag::Grid& g = slab.grid();
  const int n = slab.columns(), ghost = slab.ghost(), nxe = slab.extended_grid().nx;
  // The transport's ghost exchange brings `ghost` columns each side; the rolls' stencils reach the
  // nearest one.
  if (ghost < 1) throw std::logic_error("slab_rolls: the slab exchanges no ghost columns");
  std::vector<double> u_ext, w_ext;
  slab.extend(u.v.data(), g.nz, u_ext);
  slab.extend(w.v.data(), g.nz, w_ext);
  diag::Grid h = g;
  h.nx = n + 2;
  h.W = g.dx() * h.nx;
  diag::Field u_halo(h), w_halo(h);
  for (int k = 0; k < g.nz; ++k)
    for (int c = 0; c < h.nx; ++c) {
      const size_t e = static_cast<size_t>(ghost - 1 + c) + static_cast<size_t>(nxe) * k;
      u_halo(c, k) = u_ext[e];
      w_halo(c, k) = w_ext[e];
    }
  const diag::BlockFlow f = diag::block_flow(g, slab.first(), std::move(u_halo), std::move(w_halo));
  const diag::StreamfunctionSums own = diag::streamfunction_sums(f);
  double max_abs_psi = own.max_abs_psi;  // the thresholds of every rank's labelling are the grid's
  MPI_Allreduce(MPI_IN_PLACE, &max_abs_psi, 1, MPI_DOUBLE, MPI_MAX, slab.comm());
  std::vector<double> records;
  slab.gather_records_to_output_rank(diag::pack_roll_block(diag::label_roll_regions(f, own, max_abs_psi, opt)), records);
  if (!slab.is_output_rank()) return {};
  return diag::merge_rolls(diag::unpack_roll_blocks(records), g.nx, opt);
}

}  // namespace granrt::continuum
