#pragma once
// Face coefficients of the concentration equation
//
//   dc/dt + div(c u) + d/dz(w_s c (1 - c)) = d/dx(D_x dc/dx) + d/dz(D_z dc/dz)
//
//   ws(i, k): segregation prefactor w_s at z-face k of column i (k = 0..nz), m/s
//             (F_seg = w_s c (1 - c); see closures/segregation_velocity.hpp)
//   Dx(i, k): D_x at x-face i of row k (between cells i-1 and i, periodic), m^2/s
//   Dz(i, k): D_z at z-face k of column i, m^2/s
// Wall faces (k = 0, k = nz) carry no flux whatever is stored there.
//
// A CoefficientFn maps the current c (and t) to these arrays. The closure version
// recomputes the base flow of every column from c at each call (cheap: O(nx nz)),
// so w_s and D follow the evolving shear rate, d_bar and density.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt {
class Case;
}

namespace granrt::continuum {

struct TransportCoefficients {
  std::vector<double> ws;  ///< z-faces, size nx (nz + 1), m/s
  std::vector<double> Dx;  ///< x-faces, size nx nz, m^2/s
  std::vector<double> Dz;  ///< z-faces, size nx (nz + 1), m^2/s
  /// z-faces: |w_s| + |dw_s/dc|/4, the Lipschitz bound of F_seg = w_s c (1 - c), when w_s
  /// depends on c (duan, asymmetric laws); empty when |w_s| is the bound.
  std::vector<double> ws_rate;
  /// What bounds the explicit step (transport/transport_operator.hpp): ws_rate if set, else ws.
  const std::vector<double>& segregation_rate() const { return ws_rate.empty() ? ws : ws_rate; }
  void resize(const diag::Grid& g);
};

using CoefficientFn = std::function<void(const std::vector<double>& c, double t, TransportCoefficients& out)>;

/// Coefficients fixed in space and time (verification): ws, Dx, Dz everywhere.
CoefficientFn constant_coefficients(const diag::Grid& g, double ws, double Dx, double Dz);
/// Coefficients prescribed as functions of position only (verification):
/// ws(z), Dx(x, z), Dz(z) sampled at the faces.
CoefficientFn prescribed_coefficients(const diag::Grid& g, std::function<double(double z)> ws,
                                      std::function<double(double x, double z)> Dx,
                                      std::function<double(double z)> Dz);

/// The calibrated closures: w_s(c_f, gammadot_f, p_f) and D = kappa gammadot_f d_bar(c_f)^2
/// at each face, with c_f the mean of the two cells and gammadot_f, p_f from the base flow.
class ClosureCoefficients {
 public:
  struct Switches {
    bool segregation = true;                 ///< continuum.model.segregation
    bool diffusion = true;                   ///< continuum.model.diffusion
    std::optional<double> diffusivity_value; ///< continuum.model.diffusivity_value (m^2/s): constant D
    /// From [continuum.model] of a resolved case.
    static Switches from_case(const Case& c);
  };
  ClosureCoefficients(const diag::Grid& g, const Material& m, const CalibrationFile& cal,
                      std::shared_ptr<const BaseFlow> base_flow, Switches sw);
  void operator()(const std::vector<double>& c, double t, TransportCoefficients& out) const;
  /// True when some coefficient depends on c (the implicit diffusion is then nonlinear).
  bool depends_on_c() const;
  bool has_diffusion() const { return sw_.diffusion; }

 private:
  diag::Grid g_;
  Material m_;
  SegregationVelocity seg_;
  Diffusivity diff_;
  std::shared_ptr<const BaseFlow> base_;
  Switches sw_;
  std::vector<double> wall_drift_;  // the basal wall term of w_s at each z-face height (m/s; grid-only)
  mutable BaseFlowState state_;  // scratch (one integrator per object)
};

}  // namespace granrt::continuum
