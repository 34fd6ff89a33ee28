// [continuum] and [continuum.model]: the 2D x–z continuum solver.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_continuum_keys(Schema& s) {
  s.integer("continuum.nx", 128, "-", "Finite-volume cells across x", 4, 16384);
  s.integer("continuum.nz", 32, "-", "Finite-volume cells along z", 4, 16384);
  s.string("continuum.calibration", "default",
           "Closure file: a name NAME for calibration/NAME.toml (\"default\": literature values, \"study\": measured by "
           "granrt calibrate for the study's materials, or any other file kept there, e.g. \"columns\") or a path");
  s.choice("continuum.top_bc", "free_slip", {"free_slip", "no_slip"}, "Tangential condition at the top (w = 0 always)");
  s.choice("continuum.bottom_bc", "no_slip", {"no_slip", "free_slip"}, "Tangential condition at the base (w = 0 always)");
  s.choice("continuum.base_flow", "column", {"column", "full"},
           "Downslope flow: column-wise 1D mu(I) (Bagnold) or full 2D y-momentum balance (PETSc SNES)");
  s.choice("continuum.stokes_solver", "auto", {"auto", "direct", "iterative"},
           "Stokes solve: direct (MUMPS LU), iterative (fieldsplit Schur + multigrid), auto by grid size");
  s.choice("continuum.coupling", "every_rhs", {"every_rhs", "per_step"},
           "Stokes velocity recomputed at every explicit stage (keeps the IMEX order) or once per step (lagged, first order)");
  auto& r = s.real("continuum.rtol", 1e-4, "-", "ARKODE relative tolerance", 0.0, 1.0);
  r.min_inclusive = false;
  auto& a = s.real("continuum.atol", 1e-7, "-", "ARKODE absolute tolerance on c", 0.0, 1.0);
  a.min_inclusive = false;
  auto& m = s.real("continuum.max_dt", 0.5, "s", "Largest time step", 0.0, 1e6);
  m.min_inclusive = false;
  auto& f = s.real("continuum.min_dt", 1e-10, "s", "Time-step floor: a step collapsing below it fails the run", 0.0, 1.0);
  f.min_inclusive = false;

  s.boolean("continuum.model.segregation", true, "Segregation flux w_s c (1 - c) along z");
  s.boolean("continuum.model.diffusion", true, "Diffusive flux D grad c");
  s.choice("continuum.model.viscosity", "mu_I", {"mu_I", "constant"},
           "Transverse-flow viscosity: secant mu(I) p / gammadot of the base flow, or constant");
  auto& v = s.real("continuum.model.viscosity_value", 1.0, "Pa s", "Viscosity for viscosity = \"constant\"", 0.0, 1e12);
  v.min_inclusive = false;
  s.choice("continuum.model.density", "calibrated", {"calibrated", "linear"},
           "Bulk density: phi(c) (rho_s (1 - c) + rho_l c) from the calibration, or linear between density_small and density_large");
  auto& ds = s.real("continuum.model.density_small", 800.0, "kg/m^3", "Bulk density at c = 0 for density = \"linear\"", 0.0, 1e6);
  ds.min_inclusive = false;
  auto& dl = s.real("continuum.model.density_large", 1200.0, "kg/m^3", "Bulk density at c = 1 for density = \"linear\"", 0.0, 1e6);
  dl.min_inclusive = false;
  s.optional_real("continuum.model.diffusivity_value", "m^2/s",
                  "Constant diffusivity D; overrides the kappa gammadot d_bar^2 law when set", 0.0, 1e6);
}
}  // namespace granrt
