// Shear-induced and collective diffusivity (see closures/diffusivity.hpp).
#include "granrt/continuum/closures/diffusivity.hpp"

#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

double Diffusivity::D_x(double c, double gammadot, const Material& m) const {
  const double d = m.d_bar(c);
  return kappa_x * gammadot * d * d;
}
double Diffusivity::D_z(double c, double gammadot, const Material& m) const {
  const double d = m.d_bar(c);
  return (kappa_z + kappa_collective * c * (1.0 - c)) * gammadot * d * d;
}
double Diffusivity::dDz_dc(double c, double gammadot, const Material& m) const {
  const double d = m.d_bar(c), dd_dc = m.d_bar(1.0) - m.d_bar(0.0);  // d_bar is linear in c
  const double k = kappa_z + kappa_collective * c * (1.0 - c), dk_dc = kappa_collective * (1.0 - 2.0 * c);
  return gammadot * (dk_dc * d * d + 2.0 * k * d * dd_dc);
}

}  // namespace granrt::continuum
