// [material]: the two grain species (model.md §2). Small = reference species.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_material_keys(Schema& s) {
  s.real("material.d_small", 6e-3, "m", "Nominal diameter d of the small particles", 1e-6, 1.0).min_inclusive = true;
  s.real("material.rho_small", 1308.0, "kg/m^3", "Material density of the small particles (cellulose acetate)", 1.0, 1e5);
  s.real("material.size_ratio", 2.0, "-", "R_d = d_large / d_small", 1.0, 4.0);
  s.real("material.density_ratio", 1.5, "-", "R_rho = rho_large / rho_small", 0.1, 10.0);
  auto& e = s.real("material.restitution", 0.87, "-", "Normal coefficient of restitution e (all pairs)", 0.0, 1.0);
  e.min_inclusive = false;
  s.real("material.friction", 0.7, "-", "Coulomb sliding friction coefficient mu (all pairs)", 0.0, 10.0);
  auto& p = s.real("material.polydispersity", 0.05, "-",
                   "Half-width of the uniform diameter distribution, fraction of the nominal diameter", 0.0, 0.5);
  p.max_inclusive = false;
}
}  // namespace granrt
