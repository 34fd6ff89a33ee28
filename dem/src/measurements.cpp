// Measured quantities (see measurements.hpp): energies in J, momentum kg m/s,
// contact moments N m. Sums in index order.
#include "granrt/dem/measurements.hpp"

#include <cmath>

#include "granrt/dem/contact/contact_law.hpp"

namespace granrt::dem {

double translational_kinetic_energy(const Particles& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.n_moving; ++i)
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return e;
}

double kinetic_energy(const Particles& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.n_moving; ++i) {
    const double I = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
         0.5 * I * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  }
  return e;
}

std::array<double, 3> momentum(const Particles& p) {
  std::array<double, 3> m{0, 0, 0};
  for (std::size_t i = 0; i < p.n_moving; ++i) {
    m[0] += p.mass[i] * p.vx[i];
    m[1] += p.mass[i] * p.vy[i];
    m[2] += p.mass[i] * p.vz[i];
  }
  return m;
}

std::array<double, 3> mean_velocity(const Particles& p) {
  std::array<double, 3> m = momentum(p);
  double M = 0;
  for (std::size_t i = 0; i < p.n_moving; ++i) M += p.mass[i];
  if (M > 0)
    for (double& c : m) c /= M;
  return m;
}

double elastic_energy(const Particles& p, const NeighborList& list, const ContactHistory& hist, const PeriodicBox& box,
                      const PairCoefficients& coef, bool floor) {
  const auto sx = box.shift_x(), sy = box.shift_y();
  double e = 0;
  // The case's laws (contact/contact_model.hpp), chosen once for the sum.
  contact::with_model(coef.model(), [&](auto model) {
    using Normal = contact::NormalLaw<decltype(model)::normal>;
    using Tangential = contact::TangentialLaw<decltype(model)::tangential>;
    for (std::size_t k = 0; k < list.pairs(); ++k) {
      const int i = list.first()[k], j = list.second()[k];
      const double dx = p.x[i] - p.x[j] + sx[list.shift_code()[k]];
      const double dy = p.y[i] - p.y[j] + sy[list.shift_code()[k]];
      const double dz = p.z[i] - p.z[j];
      const double rsum = p.radius[i] + p.radius[j];
      const double delta = rsum - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta <= 0) continue;
      const PairCoefficient& c = coef(p.species[i], p.species[j]);
      const double xi[3] = {hist.xi_x[k], hist.xi_y[k], hist.xi_z[k]};
      e += Normal::energy(c.k_n, p.radius[i] * p.radius[j] / rsum, delta) + Tangential::energy(c.k_t, xi);
    }
    if (floor)
      for (std::size_t i = 0; i < p.n_moving; ++i) {
        const double delta = p.radius[i] - p.z[i];
        if (delta <= 0) continue;
        const PairCoefficient& c = coef(p.species[i], kBase);
        const double xi[3] = {p.hwx[i], p.hwy[i], p.hwz[i]};
        e += Normal::energy(c.k_n, p.radius[i], delta) + Tangential::energy(c.k_t, xi);
      }
  });
  return e;
}

std::vector<double> contact_moments(const Particles& p, const NeighborList& list, const ContactForces& forces,
                                    const PeriodicBox& box, bool floor) {
  std::vector<double> w(9 * p.size(), 0.0);
  const auto sx = box.shift_x(), sy = box.shift_y();
  const auto& FX = forces.pair_fx();
  const auto& FY = forces.pair_fy();
  const auto& FZ = forces.pair_fz();
  for (std::size_t k = 0; k < list.pairs() && k < FX.size(); ++k) {
    if (FX[k] == 0.0 && FY[k] == 0.0 && FZ[k] == 0.0) continue;
    const int i = list.first()[k], j = list.second()[k];
    const double l[3] = {p.x[i] - p.x[j] + sx[list.shift_code()[k]], p.y[i] - p.y[j] + sy[list.shift_code()[k]],
                         p.z[i] - p.z[j]};
    const double f[3] = {FX[k], FY[k], FZ[k]};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double h = 0.5 * l[a] * f[b];
        w[9 * i + 3 * a + b] += h;
        w[9 * j + 3 * a + b] += h;
      }
  }
  if (floor && forces.floor_fz().size() == p.n_moving)
    for (std::size_t i = 0; i < p.n_moving; ++i) {
      const double f[3] = {forces.floor_fx()[i], forces.floor_fy()[i], forces.floor_fz()[i]};
      if (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0) continue;
      for (int b = 0; b < 3; ++b) w[9 * i + 6 + b] += p.z[i] * f[b];
    }
  return w;
}

}  // namespace granrt::dem
