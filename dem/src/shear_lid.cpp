// The moving rough lid of the plane-shear cell (see shear_lid.hpp). SI units.
#include "granrt/dem/shear_lid.hpp"

#include <cmath>

#include "granrt/dem/contact_forces.hpp"
#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/contact/contact_law.hpp"
#include "granrt/dem/pair_coefficients.hpp"
#include "granrt/dem/particles.hpp"

namespace granrt::dem {

void ShearLid::drift(Particles& p, double dt) {
  const double ddy = speed * dt, ddz = w * dt;
  for (std::size_t i = begin; i < end; ++i) {
    p.y[i] += ddy;
    p.z[i] += ddz;
    p.vx[i] = 0.0;
    p.vy[i] = speed;
    p.vz[i] = w;
  }
  dy += ddy;
  dz += ddz;
}

double ShearLid::displacement() const { return std::sqrt(dy * dy + dz * dz); }

void ShearLid::on_rebuild(Particles& p, double L) {
  for (std::size_t i = begin; i < end; ++i) {
    const double k = std::floor(p.y[i] / L);
    p.y[i] -= k * L;
    p.image_y[i] += static_cast<std::int32_t>(k);
  }
  dy = dz = 0.0;
}

double ShearLid::height(const Particles& p) const {
  if (!active()) return 0.0;
  double s = 0;
  for (std::size_t i = begin; i < end; ++i) s += p.z[i];
  return s / static_cast<double>(end - begin);
}

double apply_ceiling(ShearLid& lid, Particles& p, const PairCoefficients& coef) {
  lid.ceiling_contacts = 0;
  if (!lid.active()) return 0.0;
  const double zc = lid.height(p);
  double reaction = 0;
  // The case's normal law, chosen once for the sweep; the ceiling is a frozen flat partner.
  contact::with_model(coef.model(), [&](auto model) {
    using Normal = contact::NormalLaw<decltype(model)::normal>;
    for (std::size_t i = 0; i < p.n_moving; ++i) {
      const double delta = p.z[i] + p.radius[i] - zc;
      if (delta <= 0) continue;
      const PairCoefficient& c = coef(p.species[i], kBase);
      const contact::ContactCoefficients<double> k{c.k_n, c.gamma_n, c.k_t, 0.0, c.gamma_t, c.mu};
      double gamma_t;
      // Normal n = -z (from the ceiling into the grain); v_n is the grain's velocity along n.
      const double fn = Normal::force(k, contact::ContactPartners<double>{p.radius[i], p.mass[i]}, delta,
                                      -(p.vz[i] - lid.w), gamma_t);
      p.fz[i] -= fn;
      reaction += fn;
      ++lid.ceiling_contacts;
    }
  });
  return reaction;
}

double lid_contact_force_z(const ShearLid& lid, const NeighborList& list, const ContactForces& forces) {
  if (!lid.active()) return 0.0;
  return forces.second_particle_force_z(list, static_cast<std::int32_t>(lid.begin), static_cast<std::int32_t>(lid.end));
}

}  // namespace granrt::dem
