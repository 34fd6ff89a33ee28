// The bidisperse mixture from a case (see mixture.hpp).
#include "granrt/mixture.hpp"

#include <cmath>
#include <numbers>

#include "granrt/case.hpp"

namespace granrt {

double Mixture::grain_volume_small() const { return std::numbers::pi / 6 * d_small * d_small * d_small; }
double Mixture::grain_volume_large() const {
  const double d = d_large();
  return std::numbers::pi / 6 * d * d * d;
}
double Mixture::inertial_number(double gammadot, double p, double c) const {
  return p > 0 ? std::abs(gammadot) * d_bar(c) / std::sqrt(p / rho_p(c)) : 0.0;
}
double Mixture::g_normal() const { return gravity * std::cos(theta); }
double Mixture::g_downslope() const { return gravity * std::sin(theta); }

Mixture Mixture::from_case(const Case& c) {
  Mixture m;
  m.d_small = c.real("material.d_small");
  m.size_ratio = c.real("material.size_ratio");
  m.rho_small = c.real("material.rho_small");
  m.density_ratio = c.real("material.density_ratio");
  m.gravity = c.real("geometry.gravity");
  m.theta = c.real("geometry.theta_deg") * std::numbers::pi / 180.0;
  return m;
}

}  // namespace granrt
