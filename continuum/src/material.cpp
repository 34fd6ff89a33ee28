// Material parameters from a case (see material.hpp).
#include "granrt/continuum/material.hpp"

#include <cmath>
#include <numbers>

#include "granrt/case.hpp"

namespace granrt::continuum {

double Material::g_normal() const { return gravity * std::cos(theta); }
double Material::g_downslope() const { return gravity * std::sin(theta); }

Material Material::from_case(const Case& c) {
  Material m;
  m.d_small = c.real("material.d_small");
  m.size_ratio = c.real("material.size_ratio");
  m.rho_small = c.real("material.rho_small");
  m.density_ratio = c.real("material.density_ratio");
  m.gravity = c.real("geometry.gravity");
  m.theta = c.real("geometry.theta_deg") * std::numbers::pi / 180.0;
  return m;
}

}  // namespace granrt::continuum
