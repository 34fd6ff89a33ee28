// Coarse-grained contact + kinetic stress (see stress_field.hpp).
#include "granrt/dem/stress_field.hpp"

#include <array>
#include <stdexcept>

#include "granrt/dem/particles.hpp"
#include "granrt/diagnostics/coarse_grain.hpp"

namespace granrt::dem {

StressFields coarse_grain_stress(const Particles& p, const std::vector<double>& W, const diag::Grid& g, double sigma,
                                 double L) {
  if (W.size() != 9 * p.size()) throw std::invalid_argument("coarse_grain_stress: contact moments do not match the particles");
  // Components in the order xx, yy, zz, xy, xz, yz: (a, b) index pairs.
  static constexpr std::array<std::array<int, 2>, 6> ab{{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};
  std::array<std::vector<diag::ParticleSample>, 6> contact, mvv;
  std::array<std::vector<diag::ParticleSample>, 3> mv;
  std::vector<diag::ParticleSample> mass;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int c = 0; c < 6; ++c) {
      const int a = ab[c][0], b = ab[c][1];
      const double w = 0.5 * (W[9 * i + 3 * a + b] + W[9 * i + 3 * b + a]);
      if (w != 0.0) contact[c].push_back({p.x[i], p.z[i], w});
    }
    if (i >= p.n_moving) continue;
    const double v[3] = {p.vx[i], p.vy[i], p.vz[i]};
    const double m = p.mass[i];
    mass.push_back({p.x[i], p.z[i], m});
    for (int a = 0; a < 3; ++a) mv[a].push_back({p.x[i], p.z[i], m * v[a]});
    for (int c = 0; c < 6; ++c) mvv[c].push_back({p.x[i], p.z[i], m * v[ab[c][0]] * v[ab[c][1]]});
  }
  const diag::Field rho = diag::coarse_grain(g, mass, sigma, L);
  std::array<diag::Field, 3> mom;
  for (int a = 0; a < 3; ++a) mom[a] = diag::coarse_grain(g, mv[a], sigma, L);
  std::array<diag::Field, 6> total;
  diag::Field pk(g);
  for (int c = 0; c < 6; ++c) {
    total[c] = diag::coarse_grain(g, contact[c], sigma, L);
    const diag::Field flux = diag::coarse_grain(g, mvv[c], sigma, L);
    const int a = ab[c][0], b = ab[c][1];
    for (std::size_t j = 0; j < g.size(); ++j) {
      // rho u_a u_b = (rho u_a)(rho u_b) / rho; no mass, no kinetic stress.
      const double k = rho.v[j] > 0 ? flux.v[j] - mom[a].v[j] * mom[b].v[j] / rho.v[j] : 0.0;
      total[c].v[j] += k;
      if (c < 3) pk.v[j] += k / 3.0;
    }
  }
  StressFields s;
  s.sxx = total[0];
  s.syy = total[1];
  s.szz = total[2];
  s.sxy = total[3];
  s.sxz = total[4];
  s.syz = total[5];
  s.p = diag::Field(g);
  for (std::size_t j = 0; j < g.size(); ++j) s.p.v[j] = (s.sxx.v[j] + s.syy.v[j] + s.szz.v[j]) / 3.0;
  s.p_kinetic = pk;
  s.tau_yz = diag::Field(g);
  for (std::size_t j = 0; j < g.size(); ++j) s.tau_yz.v[j] = -s.syz.v[j];
  return s;
}

}  // namespace granrt::dem
