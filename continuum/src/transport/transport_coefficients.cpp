// Face coefficients of the concentration equation (see transport/transport_coefficients.hpp).
#include "granrt/continuum/transport/transport_coefficients.hpp"

#include <cmath>
#include <stdexcept>

#include "granrt/case.hpp"
#include "granrt/diagnostics/segregation.hpp"

namespace granrt::continuum {

void TransportCoefficients::resize(const diag::Grid& g) {
  ws.assign(g.size() + g.nx, 0.0);
  Dx.assign(g.size(), 0.0);
  Dz.assign(g.size() + g.nx, 0.0);
  ws_rate.clear();
}

CoefficientFn constant_coefficients(const diag::Grid& g, double ws, double Dx, double Dz) {
  return [g, ws, Dx, Dz](const std::vector<double>&, double, TransportCoefficients& out) {
    out.resize(g);
    std::fill(out.ws.begin(), out.ws.end(), ws);
    std::fill(out.Dx.begin(), out.Dx.end(), Dx);
    std::fill(out.Dz.begin(), out.Dz.end(), Dz);
  };
}

CoefficientFn prescribed_coefficients(const diag::Grid& g, std::function<double(double)> ws,
                                      std::function<double(double, double)> Dx, std::function<double(double)> Dz) {
  // Sample once: the coefficients do not change.
  auto tab = std::make_shared<TransportCoefficients>();
  tab->resize(g);
  for (int k = 0; k <= g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      tab->ws[g.index(i, 0) + static_cast<size_t>(g.nx) * k] = ws(k * g.dz());
      tab->Dz[g.index(i, 0) + static_cast<size_t>(g.nx) * k] = Dz(k * g.dz());
    }
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) tab->Dx[g.index(i, k)] = Dx(i * g.dx(), g.z(k));
  return [tab](const std::vector<double>&, double, TransportCoefficients& out) { out = *tab; };
}

ClosureCoefficients::Switches ClosureCoefficients::Switches::from_case(const Case& c) {
  Switches s;
  s.segregation = c.flag("continuum.model.segregation");
  s.diffusion = c.flag("continuum.model.diffusion");
  if (c.has("continuum.model.diffusivity_value")) s.diffusivity_value = c.real("continuum.model.diffusivity_value");
  return s;
}

ClosureCoefficients::ClosureCoefficients(const diag::Grid& g, const Material& m, const CalibrationFile& cal,
                                         std::shared_ptr<const BaseFlow> base_flow, Switches sw)
    : g_(g), m_(m), seg_(cal.segregation), diff_(cal.diffusivity), base_(std::move(base_flow)), sw_(sw) {
  const bool need_shear = sw_.segregation || (sw_.diffusion && !sw_.diffusivity_value);
  if (need_shear && !base_) throw std::logic_error("ClosureCoefficients: a base flow is needed for w_s and D");
  if (sw_.diffusivity_value && *sw_.diffusivity_value < 0.0)
    throw std::logic_error("ClosureCoefficients: negative diffusivity_value");
  // The basal wall term of w_s at each face height (closures/segregation_velocity.hpp): it
  // depends on the grid only.
  wall_drift_.assign(static_cast<size_t>(g_.nz) + 1, 0.0);
  if (sw_.segregation && seg_.has_wall_term())
    for (int k = 0; k <= g_.nz; ++k) wall_drift_[static_cast<size_t>(k)] = seg_.wall_drift(k * g_.dz(), m_);
}

bool ClosureCoefficients::depends_on_c() const {
  return sw_.segregation || (sw_.diffusion && !sw_.diffusivity_value);
}

void ClosureCoefficients::operator()(const std::vector<double>& c, double, TransportCoefficients& out) const {
  out.resize(g_);
  const int nx = g_.nx, nz = g_.nz;
  const bool need_shear = sw_.segregation || (sw_.diffusion && !sw_.diffusivity_value);
  if (need_shear) base_->compute(c, state_);
  const bool c_dependent_ws = sw_.segregation && (seg_.law != SegregationLaw::fan || seg_.inertial_dependence);
  if (c_dependent_ws) out.ws_rate.assign(out.ws.size(), 0.0);
  else out.ws_rate.clear();
  // The column term of w_s: SI of each column, solid-volume weighted like the run's SI
  // (closures/segregation_velocity.hpp; docs/calibration.md §16).
  std::vector<double> column_shift;
  if (sw_.segregation && seg_.has_column_term()) {
    diag::Field c_field(g_), phi(g_);
    c_field.v = c;
    phi.v = state_.phi;
    const std::vector<double> si = diag::column_segregation_index(c_field, &phi);
    column_shift.resize(si.size());
    for (size_t i = 0; i < si.size(); ++i) column_shift[i] = seg_.column_drift(si[i], m_);
  }
  // z-faces (interior only; the walls carry no flux).
  for (int k = 1; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const size_t f = i + static_cast<size_t>(nx) * k;
      const double cf = 0.5 * (c[g_.index(i, k - 1)] + c[g_.index(i, k)]);
      if (sw_.segregation)
        out.ws[f] = seg_.w_s(cf, state_.gammadot_face[f], state_.p_face[f], m_) +
                    (column_shift.empty() ? 0.0 : column_shift[static_cast<size_t>(i)]) + wall_drift_[static_cast<size_t>(k)];
      if (c_dependent_ws)
        out.ws_rate[f] =
            std::fabs(out.ws[f]) + 0.25 * std::fabs(seg_.dws_dc(cf, state_.gammadot_face[f], state_.p_face[f], m_));
      if (sw_.diffusion)
        out.Dz[f] = sw_.diffusivity_value ? *sw_.diffusivity_value : diff_.D_z(cf, state_.gammadot_face[f], m_);
    }
  // x-faces: between cells i-1 and i of row k, shear rate averaged over the two cells.
  if (sw_.diffusion)
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const size_t a = g_.index(i == 0 ? nx - 1 : i - 1, k), b = g_.index(i, k);
        if (sw_.diffusivity_value) {
          out.Dx[b] = *sw_.diffusivity_value;
        } else {
          const double cf = 0.5 * (c[a] + c[b]);
          out.Dx[b] = diff_.D_x(cf, 0.5 * (state_.gammadot[a] + state_.gammadot[b]), m_);
        }
      }
}

}  // namespace granrt::continuum
