// The continuum model of a case (see drivers/continuum_model.hpp).
#include "granrt/continuum/drivers/continuum_model.hpp"

#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/continuum/stokes/petsc_session.hpp"

namespace granrt::continuum {

namespace {
ImexOptions imex_options(const Case& c) {
  ImexOptions o = ImexOptions::from_case(c);
  o.coupling = c.str("continuum.coupling") == "per_step" ? VelocityCoupling::per_step : VelocityCoupling::every_rhs;
  return o;
}

std::shared_ptr<const BaseFlow> base_flow_if(bool wanted, const Case& c, const CalibrationFile& cal, const diag::Grid& g,
                                             const std::vector<std::string>& petsc_args) {
  if (!wanted) return nullptr;
  return std::shared_ptr<const BaseFlow>(make_base_flow(c, cal, g, petsc_args));
}

ClosureCoefficients::Switches switches(const ContinuumModel& m, const Case& c) {
  ClosureCoefficients::Switches sw;
  sw.segregation = m.segregation;
  sw.diffusion = m.diffusion;
  if (m.constant_D) sw.diffusivity_value = c.real("continuum.model.diffusivity_value");
  return sw;
}

// The closures and the flow see the base flow only when the model needs it (as without the
// caller's extra request), so a channel run and a continuum run of one case solve one problem.
std::shared_ptr<const BaseFlow> used_base(const ContinuumModel& m) { return m.need_base ? m.base : nullptr; }

// Built just before the transverse flow, whose Stokes solver needs PETSc (initialised here, once).
std::shared_ptr<ClosureCoefficients> make_closures(const ContinuumModel& m, const Case& c) {
  PetscSession::ensure_initialized();
  return std::make_shared<ClosureCoefficients>(m.grid, m.material, m.calibration, used_base(m), switches(m, c));
}
}  // namespace

ContinuumModel::ContinuumModel(const Case& c, const std::vector<std::string>& petsc_args, bool always_base,
                               MPI_Comm comm)
    : grid(continuum_grid(c)),
      calibration(load_calibration(c.str("continuum.calibration"))),
      material(Material::from_case(c)),
      segregation(c.flag("continuum.model.segregation")),
      diffusion(c.flag("continuum.model.diffusion")),
      constant_D(c.has("continuum.model.diffusivity_value")),
      mu_I(c.str("continuum.model.viscosity") == "mu_I"),
      need_base(mu_I || segregation || (diffusion && !constant_D)),
      base(base_flow_if(need_base || always_base, c, calibration, grid, petsc_args)),
      imex(imex_options(c)),
      closures(make_closures(*this, c)),
      flow(c, calibration, grid, used_base(*this), petsc_args, comm) {
  problem.grid = grid;
  problem.coefficients = [cl = closures](const std::vector<double>& cc, double tt, TransportCoefficients& out) {
    (*cl)(cc, tt, out);
  };
  problem.coefficients_depend_on_c = closures->depends_on_c();
  problem.diffusion = diffusion;
  problem.velocity = [this](const std::vector<double>& cc, double, FaceVelocity& uw) { flow.solve(cc, uw); };
}

}  // namespace granrt::continuum
