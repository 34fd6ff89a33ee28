// Closures of a case for the stability analysis (see column_model.hpp).
#include "granrt/continuum/stability/column_model.hpp"

#include "granrt/case.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

ColumnModel ColumnModel::from_case(const Case& c) {
  ColumnModel m;
  m.material = Material::from_case(c);
  m.calibration = load_calibration(c.str("continuum.calibration"));
  m.switches = ClosureCoefficients::Switches::from_case(c);
  m.viscosity_mu_I = c.str("continuum.model.viscosity") == "mu_I";
  m.viscosity_value = c.real("continuum.model.viscosity_value");
  m.density_linear = c.str("continuum.model.density") == "linear";
  m.density_small = c.real("continuum.model.density_small");
  m.density_large = c.real("continuum.model.density_large");
  m.bottom = parse_wall_bc(c.str("continuum.bottom_bc"), "continuum.bottom_bc");
  m.top = parse_wall_bc(c.str("continuum.top_bc"), "continuum.top_bc");
  m.H = c.length_m("geometry.H");
  // Fail early (InputError naming theta and the admissible range) if the base flow cannot exist.
  if (m.needs_base_flow()) (void)m.base_flow(8);
  return m;
}

std::shared_ptr<const ColumnBaseFlow> ColumnModel::base_flow(int nz) const {
  if (!needs_base_flow()) return nullptr;
  diag::Grid g;
  g.nx = 1;
  g.nz = nz;
  g.W = H;  // a single column: W is irrelevant
  g.H = H;
  return std::make_shared<ColumnBaseFlow>(g, material, calibration.mu_of_i, calibration.packing,
                                          calibration.viscosity.surface_layer);
}

double ColumnModel::bulk_density(double c) const {
  if (density_linear) return density_small * (1.0 - c) + density_large * c;
  return calibration.packing.bulk_density(c, material);
}

double ColumnModel::bulk_density_dc(double c) const {
  if (density_linear) return density_large - density_small;
  const Packing& p = calibration.packing;
  return p.dphi_dc(c) * material.rho_p(c) + p.phi(c) * (material.rho_large() - material.rho_small);
}

}  // namespace granrt::continuum::stability
