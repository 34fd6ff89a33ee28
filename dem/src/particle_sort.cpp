// Spatial re-sort: stable counting sort of the moving particles by cell index.
#include "granrt/dem/particle_sort.hpp"

namespace granrt::dem {

std::vector<std::size_t> spatial_order(const Particles& p, const CellGrid& g) {
  const std::size_t nm = p.n_moving, nc = g.cells();
  std::vector<std::size_t> count(nc + 1, 0);
  for (std::size_t i = 0; i < nm; ++i) ++count[g.cell_of[i] + 1];
  for (std::size_t c = 0; c < nc; ++c) count[c + 1] += count[c];
  std::vector<std::size_t> order(nm);
  for (std::size_t i = 0; i < nm; ++i) order[count[g.cell_of[i]]++] = i;
  return order;
}

}  // namespace granrt::dem
