// Spatial re-sort: stable counting sort of the moving particles by (z sub-layer, y cell, x cell).
//
// Each cell layer is split into kLayersPerCell sub-layers in z, and the key is ordered z
// sub-layer slowest, then y cell, then x cell. Why finer than cells: the engine splits the
// particles between threads by index ranges, i.e. by height; the particles one thread reads
// from the other's range are those within one cutoff of the split, and with whole-cell
// layers they are spread over a full layer of indices. Sub-layers make them contiguous, so
// fewer cache lines cross between cores every step (docs/performance-dem.md, the finer sort).
#include "granrt/dem/particle_sort.hpp"

#include <algorithm>
#include <cmath>

namespace granrt::dem {

namespace {
constexpr int kLayersPerCell = 4;
}

std::vector<std::size_t> spatial_order(const Particles& p, const CellGrid& g) {
  const std::size_t nm = p.n_moving, nxy = static_cast<std::size_t>(g.nx) * g.ny;
  const std::size_t nk = nxy * g.nz * kLayersPerCell;
  std::vector<std::size_t> key(nm), count(nk + 1, 0);
  for (std::size_t i = 0; i < nm; ++i) {
    const std::size_t c = g.cell_of[i], cz = c / nxy, cxy = c % nxy;
    const double s = (p.z[i] - g.z_min) / g.wz - static_cast<double>(cz);  // position within the cell layer, [0, 1)
    const int sub = std::clamp(static_cast<int>(std::floor(s * kLayersPerCell)), 0, kLayersPerCell - 1);
    key[i] = (cz * kLayersPerCell + sub) * nxy + cxy;
    ++count[key[i] + 1];
  }
  for (std::size_t k = 0; k < nk; ++k) count[k + 1] += count[k];
  std::vector<std::size_t> order(nm);
  for (std::size_t i = 0; i < nm; ++i) order[count[key[i]]++] = i;
  return order;
}

}  // namespace granrt::dem
