// The analytic growth rate of a two-layer case (growth_rate_reference.hpp).
#include "growth_rate_reference.hpp"

#include <cmath>
#include <numbers>

#include "granrt/errors.hpp"
#include "rt_analytic.hpp"

namespace granrt::benchmarks {

double rt_linear_growth_rate(const Case& c) {
  if (c.str("continuum.model.viscosity") != "constant" || c.str("continuum.model.density") != "linear")
    throw InputError("rt_linear_growth_rate: needs continuum.model.viscosity = constant and density = linear");
  namespace rt = continuum::rt;
  const double H = c.length_m("geometry.H"), b = c.real("initial.interface_height") * H;
  rt::TwoLayerSetup s;
  s.thickness_bottom = b;
  s.thickness_top = H - b;
  s.viscosity_bottom = s.viscosity_top = c.real("continuum.model.viscosity_value");
  s.density_bottom = c.real("continuum.model.density_small");  // c = 0 below the interface
  s.density_top = c.real("continuum.model.density_large");     // c = 1 above
  s.gravity = c.real("geometry.gravity") * std::cos(c.real("geometry.theta_deg") * std::numbers::pi / 180);
  s.bottom = continuum::parse_wall_bc(c.str("continuum.bottom_bc"), "continuum.bottom_bc");
  s.top = continuum::parse_wall_bc(c.str("continuum.top_bc"), "continuum.top_bc");
  const double lambda = c.real("initial.perturbation_wavelength") * c.length_unit_m();
  return rt::growth_rate(s, 2 * std::numbers::pi / lambda);
}

}  // namespace granrt::benchmarks
