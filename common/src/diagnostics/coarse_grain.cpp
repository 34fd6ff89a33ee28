// Mass-conserving Gaussian coarse-graining of particles to the x–z grid.
#include "granrt/diagnostics/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granrt::diag {

namespace {
// Cumulative Gaussian with width sigma.
double Phi(double x, double sigma) { return 0.5 * std::erfc(-x / (sigma * std::sqrt(2.0))); }
}  // namespace

Field coarse_grain(const Grid& g, const std::vector<ParticleSample>& ps, double sigma, double L) {
  if (sigma <= 0 || L <= 0) throw std::invalid_argument("coarse_grain: sigma and L must be positive");
  Field f(g);
  const double dx = g.dx(), dz = g.dz();
  const int rx = static_cast<int>(std::ceil(4.0 * sigma / dx)) + 1;
  const int rz = static_cast<int>(std::ceil(4.0 * sigma / dz)) + 1;
  std::vector<double> wx(static_cast<size_t>(2 * rx + 1)), wz(static_cast<size_t>(g.nz));
  for (const auto& p : ps) {
    double x = std::fmod(p.x, g.W);
    if (x < 0) x += g.W;
    // x weights: exact cell integrals of the Gaussian over the periodic line (images within 4 sigma).
    const int ic = static_cast<int>(std::floor(x / dx));
    double sx = 0;
    for (int o = -rx; o <= rx; ++o) {
      const double a = (ic + o) * dx - x, b = a + dx;
      double w = Phi(b, sigma) - Phi(a, sigma);
      wx[static_cast<size_t>(o + rx)] = w;
      sx += w;
    }
    // z weights over [0, H] with the parts outside folded back by mirror images.
    const double z = std::clamp(p.z, 0.0, g.H);
    const int kc = std::min(g.nz - 1, static_cast<int>(std::floor(z / dz)));
    double sz = 0;
    const int k0 = std::max(0, kc - rz), k1 = std::min(g.nz - 1, kc + rz);
    for (int k = k0; k <= k1; ++k) {
      const double a = k * dz, b = a + dz;
      double w = Phi(b - z, sigma) - Phi(a - z, sigma);           // direct
      w += Phi(-a - z, sigma) - Phi(-b - z, sigma);                // mirror at z = 0
      w += Phi(2 * g.H - a - z, sigma) - Phi(2 * g.H - b - z, sigma);  // mirror at z = H
      wz[static_cast<size_t>(k)] = w;
      sz += w;
    }
    // Renormalise: every particle deposits exactly its weight.
    const double scale = p.weight / (sx * sz);
    for (int o = -rx; o <= rx; ++o) {
      int i = (ic + o) % g.nx;
      if (i < 0) i += g.nx;
      const double wxo = wx[static_cast<size_t>(o + rx)] * scale;
      if (wxo == 0) continue;
      for (int k = k0; k <= k1; ++k) f(i, k) += wxo * wz[static_cast<size_t>(k)];
    }
  }
  const double cell_volume = dx * dz * L;
  for (double& v : f.v) v /= cell_volume;
  return f;
}

PhaseFields coarse_grain_phases(const Grid& g, const std::vector<double>& x, const std::vector<double>& z,
                                const std::vector<double>& volume, const std::vector<bool>& is_large,
                                double sigma, double L) {
  std::vector<ParticleSample> all, large;
  all.reserve(x.size());
  for (size_t p = 0; p < x.size(); ++p) {
    all.push_back({x[p], z[p], volume[p]});
    if (is_large[p]) large.push_back({x[p], z[p], volume[p]});
  }
  PhaseFields out;
  out.phi = coarse_grain(g, all, sigma, L);
  Field lf = coarse_grain(g, large, sigma, L);
  out.c = Field(g);
  // Where almost no solid is present (above the free surface), c is undefined: report 0.
  for (size_t j = 0; j < g.size(); ++j) out.c.v[j] = out.phi.v[j] > 1e-3 ? lf.v[j] / out.phi.v[j] : 0.0;
  return out;
}

}  // namespace granrt::diag
