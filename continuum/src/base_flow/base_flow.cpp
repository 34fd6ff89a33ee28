// Column-wise mu(I) base flow (see base_flow/base_flow.hpp for the equations) and the base-flow factory.
#include "granrt/continuum/base_flow/base_flow.hpp"

#include <cmath>
#include <sstream>

#include "granrt/case.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/base_flow/full_base_flow.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

ColumnBaseFlow::ColumnBaseFlow(const diag::Grid& grid, const Material& m, const MuOfI& rheology,
                               const Packing& packing, double surface_layer)
    : grid_(grid), m_(m), rheology_(rheology), packing_(packing), surface_layer_(surface_layer) {
  rheology_.validate("base flow");
  I_theta_ = rheology_.I_of_slope(m_.theta);  // InputError outside mu_s < tan(theta) < mu_2
  if (!(surface_layer_ >= 0.0)) throw InputError("base flow: viscosity surface_layer must be >= 0");
}

void ColumnBaseFlow::compute(const std::vector<double>& c, BaseFlowState& out) const {
  const int nx = grid_.nx, nz = grid_.nz;
  const double dz = grid_.dz(), gN = m_.g_normal(), I = I_theta_, tan_theta = std::tan(m_.theta);
  const size_t nc = grid_.size(), nf = nc + static_cast<size_t>(nx);
  if (c.size() != nc) throw std::logic_error("ColumnBaseFlow::compute: c has the wrong size");
  out.grid = grid_;
  out.I = I;
  for (auto* v : {&out.rho, &out.phi, &out.p, &out.gammadot, &out.v, &out.eta}) v->assign(nc, 0.0);
  for (auto* v : {&out.p_face, &out.gammadot_face, &out.v_face}) v->assign(nf, 0.0);

  for (int i = 0; i < nx; ++i) {
    // Pressure: integrate the overburden from the free surface p(H) = 0 down (exact for
    // piecewise-constant rho).
    out.p_face[i + static_cast<size_t>(nx) * nz] = 0.0;
    for (int k = nz - 1; k >= 0; --k) {
      const size_t j = grid_.index(i, k);
      const double ck = c[j];
      out.phi[j] = packing_.phi(ck);
      out.rho[j] = packing_.bulk_density(ck, m_);
      const size_t ft = i + static_cast<size_t>(nx) * (k + 1), fb = i + static_cast<size_t>(nx) * k;
      out.p_face[fb] = out.p_face[ft] + out.rho[j] * gN * dz;
      out.p[j] = 0.5 * (out.p_face[fb] + out.p_face[ft]);
    }
    // Shear rate gammadot = A sqrt(p), A = I / (d_bar sqrt(rho_p)) constant in a cell;
    // velocity from the no-slip base, integrating sqrt(p) exactly over each cell.
    out.v_face[i] = 0.0;
    for (int k = 0; k < nz; ++k) {
      const size_t j = grid_.index(i, k);
      const double ck = c[j], dbar = m_.d_bar(ck), rp = m_.rho_p(ck);
      const double A = I / (dbar * std::sqrt(rp));  // 1/(s Pa^0.5)
      const size_t fb = i + static_cast<size_t>(nx) * k, ft = fb + nx;
      const double pb = out.p_face[fb], pt = out.p_face[ft], pc = out.p[j];
      const double dpdz = out.rho[j] * gN;  // -dp/dz, Pa/m
      out.gammadot[j] = A * std::sqrt(pc);
      out.v[j] = out.v_face[fb] + A * (2.0 / 3.0) * (std::pow(pb, 1.5) - std::pow(pc, 1.5)) / dpdz;
      out.v_face[ft] = out.v_face[fb] + A * (2.0 / 3.0) * (std::pow(pb, 1.5) - std::pow(pt, 1.5)) / dpdz;
      // One-sided face shear rates (d_bar and rho_p jump with c); the face value is their mean.
      const double below = A * std::sqrt(pb), above = A * std::sqrt(pt);
      out.gammadot_face[fb] += k == 0 ? below : 0.5 * below;
      out.gammadot_face[ft] += k == nz - 1 ? above : 0.5 * above;
      // Regularised secant viscosity (base_flow/base_flow.hpp): p -> sqrt(p^2 + p_min^2).
      const double p_min = out.rho[j] * gN * surface_layer_ * dbar;
      const double p_eff = std::sqrt(pc * pc + p_min * p_min);
      out.eta[j] = tan_theta * dbar * std::sqrt(rp * p_eff) / I;
    }
  }
}

double bagnold_velocity(double z, double H, double I_theta, double d_bar, double phi, double g_cos_theta) {
  return (2.0 / 3.0) * (I_theta / d_bar) * std::sqrt(phi * g_cos_theta) * (std::pow(H, 1.5) - std::pow(H - z, 1.5));
}

std::unique_ptr<BaseFlow> make_base_flow(const Case& c, const CalibrationFile& cal, const diag::Grid& grid,
                                         const std::vector<std::string>& petsc_args) {
  const std::string& kind = c.str("continuum.base_flow");
  if (kind == "column")
    return std::make_unique<ColumnBaseFlow>(grid, Material::from_case(c), cal.mu_of_i, cal.packing,
                                            cal.viscosity.surface_layer);
  if (kind == "full") {
    FullBaseFlowOptions o;
    o.petsc_args = petsc_args;
    return std::make_unique<FullBaseFlow>(grid, Material::from_case(c), cal.mu_of_i, cal.packing,
                                          cal.viscosity.surface_layer, o);
  }
  throw InputError("continuum.base_flow = \"" + kind + "\": expected \"column\" or \"full\"");
}

}  // namespace granrt::continuum
