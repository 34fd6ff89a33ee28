// The 1D segregation–diffusion base column (see base_state.hpp).
#include "granrt/continuum/stability/base_state.hpp"

#include "granrt/case.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

BaseColumn::BaseColumn(const Case& c, const ColumnModel& model, int nz) : model_(model) {
  if (nz < 4) throw InputError("stability.base_nz = " + std::to_string(nz) + ": at least 4 cells are needed");
  if (c.str("initial.kind") == "fields")
    throw InputError("key 'initial.kind' = \"fields\": the linear stability and the column model start from the "
                     "x-uniform homogeneous or two-layer column, not from a field snapshot");
  grid_.nx = 1;
  grid_.nz = nz;
  grid_.H = model.H;
  grid_.W = model.H;
  // The base state is the noise-free, x-uniform initial column.
  Case base = c;
  base.set("initial.noise", 0.0);
  base.set("initial.noise_kind", std::string("uniform"));
  base.set("initial.perturbation_amplitude", 0.0);
  c_ = initial_concentration(base, grid_).v;
  const bool moves = model.switches.segregation || model.switches.diffusion;
  if (!moves) return;
  auto closures = std::make_shared<ClosureCoefficients>(grid_, model.material, model.calibration,
                                                         model.base_flow(nz), model.switches);
  TransportProblem pb;
  pb.grid = grid_;
  pb.coefficients = [closures](const std::vector<double>& cc, double t, TransportCoefficients& out) {
    (*closures)(cc, t, out);
  };
  pb.coefficients_depend_on_c = closures->depends_on_c();
  pb.diffusion = model.switches.diffusion;
  integrator_ = std::make_unique<ImexIntegrator>(std::move(pb), ImexOptions::from_case(c));
  integrator_->initialize(0.0, c_);
}

BaseColumn::~BaseColumn() = default;

void BaseColumn::advance(double t) {
  if (t < t_) throw std::logic_error("BaseColumn::advance: time goes backwards");
  if (integrator_ && t > t_) {
    try {
      integrator_->advance(t);
    } catch (const RunError&) {
      // Work-around (reported to the transport branch): after a step shortened to land exactly on
      // the previous stop time, ARKODE's controller may start the next interval with a step below
      // continuum.min_dt, which ImexIntegrator reports as a collapse. Restarting from the last
      // accepted state lets ARKODE pick a fresh initial step; a genuine collapse fails again.
      integrator_->initialize(t_, c_);
      integrator_->advance(t);
    }
    c_ = integrator_->state();
  }
  t_ = t;
}

void BaseColumn::restart(double t, const std::vector<double>& c) {
  if (c.size() != c_.size()) throw std::logic_error("BaseColumn::restart: wrong state size");
  c_ = c;
  t_ = t;
  if (integrator_) integrator_->initialize(t, c);
}

double BaseColumn::segregation_index() const {
  diag::Field f(grid_), phi(grid_);
  for (int k = 0; k < grid_.nz; ++k) {
    f(0, k) = c_[static_cast<size_t>(k)];
    phi(0, k) = model_.calibration.packing.phi(c_[static_cast<size_t>(k)]);
  }
  return diag::segregation_index(f, &phi);
}

double BaseColumn::large_volume() const {
  double s = 0;
  for (double x : c_) s += x * grid_.dz();
  return s;
}

}  // namespace granrt::continuum::stability
