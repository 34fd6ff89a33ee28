// Shear-induced diffusivity (see closures/diffusivity.hpp).
#include "granrt/continuum/closures/diffusivity.hpp"

#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

double Diffusivity::D_x(double c, double gammadot, const Material& m) const {
  const double d = m.d_bar(c);
  return kappa_x * gammadot * d * d;
}
double Diffusivity::D_z(double c, double gammadot, const Material& m) const {
  const double d = m.d_bar(c);
  return kappa_z * gammadot * d * d;
}

}  // namespace granrt::continuum
