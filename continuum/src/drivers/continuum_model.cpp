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

std::shared_ptr<const ColumnSlab> slab_if(bool wanted, const diag::Grid& g, MPI_Comm comm) {
  if (!wanted) return nullptr;
  return std::make_shared<const ColumnSlab>(g, comm);
}

// Built just before the transverse flow, whose Stokes solver needs PETSc (initialised here, once).
std::shared_ptr<ClosureCoefficients> make_closures(const ContinuumModel& m, const Case& c) {
  PetscSession::ensure_initialized();
  return std::make_shared<ClosureCoefficients>(m.grid, m.material, m.calibration, used_base(m), switches(m, c));
}
}  // namespace

std::string ContinuumModel::transport_not_distributable(const Case& c, int ranks) {
  if (c.str("continuum.base_flow") != "column")
    return "continuum.base_flow = \"" + c.str("continuum.base_flow") + "\" is one solve over the whole grid";
  if (c.integer("continuum.nx") < static_cast<long long>(ColumnSlab::kTransportGhost) * ranks)
    return "continuum.nx = " + std::to_string(c.integer("continuum.nx")) + " gives fewer than " +
           std::to_string(ColumnSlab::kTransportGhost) + " columns per rank";
  return "";
}

ContinuumModel::ContinuumModel(const Case& c, const std::vector<std::string>& petsc_args, bool always_base,
                               MPI_Comm comm, bool distribute_transport)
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
      slab(slab_if(distribute_transport, grid, comm)),
      slab_base(base_flow_if(slab && need_base, c, calibration, slab ? slab->extended_grid() : grid, petsc_args)),
      closures(make_closures(*this, c)),
      flow(c, calibration, grid, used_base(*this), petsc_args, comm, slab, slab_base) {
  problem.grid = grid;
  problem.coefficients = [cl = closures](const std::vector<double>& cc, double tt, TransportCoefficients& out) {
    (*cl)(cc, tt, out);
  };
  problem.coefficients_depend_on_c = closures->depends_on_c();
  problem.diffusion = diffusion;
  problem.velocity = [this](const std::vector<double>& cc, double, FaceVelocity& uw) { flow.solve(cc, uw); };
  if (slab) {
    // The transport on the slab's extended grid: closures with a column base flow of its own there,
    // the flow from the extended concentration (transverse_flow.hpp).
    slab_closures_ = std::make_shared<ClosureCoefficients>(slab->extended_grid(), material, calibration, slab_base,
                                                           switches(*this, c));
    problem.coefficients = [cl = slab_closures_](const std::vector<double>& cc, double tt, TransportCoefficients& out) {
      (*cl)(cc, tt, out);
    };
    problem.velocity = [this](const std::vector<double>& cc, double, FaceVelocity& uw) { flow.solve_slab(cc, uw); };
    problem.slab = slab;
  }
}

}  // namespace granrt::continuum
