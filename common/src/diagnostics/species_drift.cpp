// Per-cell segregation drift of the two species (species_drift.hpp).
#include "granrt/diagnostics/species_drift.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace granrt::diag {

SpeciesDrift species_drift(const std::vector<GrainDisplacement>& grains, const Grid& grid, double interval_s) {
  if (grid.nx < 1 || grid.nz < 1 || !(grid.W > 0) || !(grid.H > 0))
    throw std::invalid_argument("species_drift: empty grid");
  SpeciesDrift d{Field(grid), Field(grid), Field(grid), Field(grid), interval_s};
  if (!(interval_s > 0)) return d;
  for (const GrainDisplacement& g : grains) {
    if (!(g.z0 >= 0 && g.z0 < grid.H) || !std::isfinite(g.x0)) continue;
    const double xw = g.x0 - grid.W * std::floor(g.x0 / grid.W);
    const int i = std::min(grid.nx - 1, static_cast<int>(xw / grid.dx()));
    const int k = std::min(grid.nz - 1, static_cast<int>(g.z0 / grid.dz()));
    if (g.large) {
      d.w_large(i, k) += g.dz;
      d.n_large(i, k) += 1;
    } else {
      d.w_small(i, k) += g.dz;
      d.n_small(i, k) += 1;
    }
  }
  for (std::size_t n = 0; n < grid.size(); ++n) {
    if (d.n_large.v[n] > 0) d.w_large.v[n] /= d.n_large.v[n] * interval_s;
    if (d.n_small.v[n] > 0) d.w_small.v[n] /= d.n_small.v[n] * interval_s;
  }
  return d;
}

std::vector<GrainDisplacement> frame_displacements(const ParticleFrame& before, const ParticleFrame& after, double W) {
  const std::size_t n = before.z.size();
  if (after.z.size() != n || before.x.size() != n || after.x.size() != n || before.species.size() != n ||
      after.species.size() != n)
    throw std::invalid_argument("frame_displacements: the frames hold different numbers of grains");
  if (!(W > 0)) throw std::invalid_argument("frame_displacements: the period W must be positive");
  std::vector<GrainDisplacement> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (before.species[i] != after.species[i])
      throw std::invalid_argument("frame_displacements: grain " + std::to_string(i) + " changed species between the frames");
    if (before.species[i] == 2) continue;
    double dx = after.x[i] - before.x[i];
    dx -= W * std::round(dx / W);
    out.push_back({before.x[i], before.z[i], dx, after.z[i] - before.z[i], before.species[i] == 1});
  }
  return out;
}

CellDrift relative_drift(const SpeciesDrift& d, int i, int k) {
  const double nl = d.n_large(i, k), ns = d.n_small(i, k);
  if (!(nl > 0 && ns > 0)) return {};
  return {d.w_large(i, k) - d.w_small(i, k), nl * ns / (nl + ns)};
}

}  // namespace granrt::diag
