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
  SpeciesDrift d{Field(grid), Field(grid), Field(grid), Field(grid), Field(grid),
                 Field(grid), Field(grid), Field(grid), interval_s};
  if (!(interval_s > 0)) return d;
  // Per cell and species: sums of dz, and of the shifted displacements and their squares in z
  // and x (shift: the cell's first grain, so that a common drift does not cancel catastrophically
  // in the variance).
  struct Spread {
    Field shift, sum, sum2;
    explicit Spread(const Grid& g) : shift(g), sum(g), sum2(g) {}
    void add(int i, int k, double e, bool first) {
      if (first) shift(i, k) = e;
      const double s = e - shift(i, k);
      sum(i, k) += s;
      sum2(i, k) += s * s;
    }
    // unbiased variance / (2 dt); 0 with fewer than two grains
    void finish(Field& D, const Field& n, double dt) const {
      for (std::size_t q = 0; q < n.v.size(); ++q) {
        const double m = n.v[q];
        if (!(m > 1)) continue;
        const double mean = sum.v[q] / m;
        D.v[q] = std::max(0.0, sum2.v[q] - m * mean * mean) / ((m - 1) * 2 * dt);
      }
    }
  };
  Spread z_large(grid), z_small(grid), x_large(grid), x_small(grid);
  for (const GrainDisplacement& g : grains) {
    if (!(g.z0 >= 0 && g.z0 < grid.H) || !std::isfinite(g.x0)) continue;
    const double xw = g.x0 - grid.W * std::floor(g.x0 / grid.W);
    const int i = std::min(grid.nx - 1, static_cast<int>(xw / grid.dx()));
    const int k = std::min(grid.nz - 1, static_cast<int>(g.z0 / grid.dz()));
    Field& w = g.large ? d.w_large : d.w_small;
    Field& n = g.large ? d.n_large : d.n_small;
    const bool first = n(i, k) == 0;
    (g.large ? z_large : z_small).add(i, k, g.dz, first);
    (g.large ? x_large : x_small).add(i, k, g.dx, first);
    w(i, k) += g.dz;
    n(i, k) += 1;
  }
  for (std::size_t q = 0; q < grid.size(); ++q) {
    if (d.n_large.v[q] > 0) d.w_large.v[q] /= d.n_large.v[q] * interval_s;
    if (d.n_small.v[q] > 0) d.w_small.v[q] /= d.n_small.v[q] * interval_s;
  }
  z_large.finish(d.Dz_large, d.n_large, interval_s);
  z_small.finish(d.Dz_small, d.n_small, interval_s);
  x_large.finish(d.Dx_large, d.n_large, interval_s);
  x_small.finish(d.Dx_small, d.n_small, interval_s);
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
