// Per-cell segregation drift of the two species (species_drift.hpp).
#include "granrt/diagnostics/species_drift.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granrt::diag {

SpeciesDrift species_drift(const std::vector<GrainDisplacement>& grains, const Grid& grid, double interval_s) {
  if (grid.nx < 1 || grid.nz < 1 || !(grid.W > 0) || !(grid.H > 0))
    throw std::invalid_argument("species_drift: empty grid");
  SpeciesDrift d{Field(grid), Field(grid), Field(grid), Field(grid), Field(grid), Field(grid), interval_s};
  if (!(interval_s > 0)) return d;
  // Sums of dz and dz^2 per cell and species; the variance about the cell mean from the shifted
  // sums (shift: the cell's first grain) so that a common drift does not cancel catastrophically.
  Field shift_large(grid), shift_small(grid), shifted_sum_large(grid), shifted_sum_small(grid);
  for (const GrainDisplacement& g : grains) {
    if (!(g.z0 >= 0 && g.z0 < grid.H) || !std::isfinite(g.x0)) continue;
    const double xw = g.x0 - grid.W * std::floor(g.x0 / grid.W);
    const int i = std::min(grid.nx - 1, static_cast<int>(xw / grid.dx()));
    const int k = std::min(grid.nz - 1, static_cast<int>(g.z0 / grid.dz()));
    Field& w = g.large ? d.w_large : d.w_small;
    Field& n = g.large ? d.n_large : d.n_small;
    Field& D = g.large ? d.Dz_large : d.Dz_small;
    Field& shift = g.large ? shift_large : shift_small;
    Field& shifted_sum = g.large ? shifted_sum_large : shifted_sum_small;
    if (n(i, k) == 0) shift(i, k) = g.dz;
    const double e = g.dz - shift(i, k);
    w(i, k) += g.dz;
    shifted_sum(i, k) += e;
    D(i, k) += e * e;  // sum of squares, divided below
    n(i, k) += 1;
  }
  auto finish = [&](Field& w, Field& D, const Field& n, const Field& shifted_sum) {
    for (std::size_t q = 0; q < grid.size(); ++q) {
      const double m = n.v[q];
      if (!(m > 0)) continue;
      w.v[q] /= m * interval_s;
      const double mean_e = shifted_sum.v[q] / m;
      D.v[q] = m > 1 ? std::max(0.0, D.v[q] - m * mean_e * mean_e) / ((m - 1) * 2 * interval_s) : 0.0;
    }
  };
  finish(d.w_large, d.Dz_large, d.n_large, shifted_sum_large);
  finish(d.w_small, d.Dz_small, d.n_small, shifted_sum_small);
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
