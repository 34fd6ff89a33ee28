#pragma once
// Downslope base flow of the mixture (model.md §4), fields on the x-z grid.
//
// Lithostatic pressure from the free surface (z = H) down:
//   p(z) = int_z^H rho(c) g cos(theta) dz'                                   (Pa)
// Steady uniform flow: shear stress / pressure = tan(theta) at every depth, so
// mu(I) = tan(theta) gives one inertial number I_theta for the whole layer:
//   I_theta = I_0 (tan theta - mu_s) / (mu_2 - tan theta)
//   gammadot(z) = I_theta sqrt(p / rho_p(c)) / d_bar(c)                      (1/s)
//   v(z) = int_0^z gammadot dz'  (no slip at the base)                        (m/s)
// For uniform c this is the Bagnold profile
//   v(z) = (2/3) (I_theta / d_bar) sqrt(phi g cos theta) (H^1.5 - (H - z)^1.5).
// Within a cell c is uniform and p is linear in z, so gammadot ~ sqrt(p) is
// integrated exactly (no quadrature error): v is exact for piecewise-constant c.
//
// Secant viscosity eta = mu(I) p / gammadot = tan(theta) d_bar sqrt(rho_p p) / I_theta
// vanishes like sqrt(p) at the free surface (gammadot -> 0 there too), which would
// leave the Stokes problem with a zero-viscosity top layer. Regularisation (why:
// the continuum breaks down within the top grain layer anyway): p is replaced by
//   p_eff = sqrt(p^2 + p_min^2),   p_min = rho(c) g cos(theta) l_reg d_bar(c),
// the overburden of l_reg (= calibration viscosity.surface_layer, default 0.5)
// grain diameters; eta_reg = tan(theta) d_bar sqrt(rho_p p_eff) / I_theta. Smooth,
// and within a relative p_min^2 / (2 p^2) of the secant value below the top layer.
// The regularisation is used only for eta, never for p, gammadot or v.
//
// Column-wise ("column" base flow): each x-column uses its own c(z), no lateral
// momentum exchange. The full 2D y-momentum balance ("full", PETSc SNES, lateral
// momentum diffusion, same pressure and field definitions) is FullBaseFlow in
// base_flow/full_base_flow.hpp; docs/base-flow.md compares the two.
#include <memory>
#include <string>
#include <vector>

#include "granrt/continuum/closures/mu_of_i.hpp"
#include "granrt/continuum/closures/packing.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt {
class Case;
}

namespace granrt::continuum {

struct CalibrationFile;

/// Base-flow fields. Cell arrays: index i + nx k (size nx nz). z-face arrays:
/// index i + nx k, k = 0..nz (face k at z = k dz; size nx (nz + 1)).
struct BaseFlowState {
  diag::Grid grid;
  double I = 0.0;                      ///< I_theta (uniform for the column solution), -
  std::vector<double> rho;             ///< bulk density rho(c), kg/m^3 (cells)
  std::vector<double> phi;             ///< solid fraction, - (cells)
  std::vector<double> p;               ///< pressure at cell centres, Pa
  std::vector<double> gammadot;        ///< shear rate dv/dz at cell centres, 1/s
  std::vector<double> v;               ///< downslope velocity at cell centres, m/s
  std::vector<double> eta;             ///< regularised secant viscosity at cell centres, Pa s
  std::vector<double> p_face;          ///< pressure at z-faces, Pa
  std::vector<double> gammadot_face;   ///< shear rate at z-faces (mean of the one-sided values), 1/s
  std::vector<double> v_face;          ///< downslope velocity at z-faces, m/s
};

class BaseFlow {
 public:
  virtual ~BaseFlow() = default;
  /// Base flow for concentration c (cells, index i + nx k). Fills every field of `out`.
  virtual void compute(const std::vector<double>& c, BaseFlowState& out) const = 0;
  virtual const diag::Grid& grid() const = 0;
  virtual std::string name() const = 0;
};

class ColumnBaseFlow final : public BaseFlow {
 public:
  /// Throws InputError unless mu_s < tan(theta) < mu_2 (message names theta and the range).
  ColumnBaseFlow(const diag::Grid& grid, const Material& m, const MuOfI& rheology, const Packing& packing,
                 double surface_layer = 0.5);
  void compute(const std::vector<double>& c, BaseFlowState& out) const override;
  const diag::Grid& grid() const override { return grid_; }
  std::string name() const override { return "column"; }
  double I_theta() const { return I_theta_; }

 private:
  diag::Grid grid_;
  Material m_;
  MuOfI rheology_;
  Packing packing_;
  double surface_layer_;
  double I_theta_;
};

/// Bagnold profile for uniform c (reference for tests and diagnostics), m/s.
double bagnold_velocity(double z, double H, double I_theta, double d_bar, double phi, double g_cos_theta);

/// The base flow selected by continuum.base_flow: "column" (ColumnBaseFlow) or "full" (FullBaseFlow,
/// whose SNES reads the -base_ options among petsc_args, the PETSc options after `--`).
std::unique_ptr<BaseFlow> make_base_flow(const Case& c, const CalibrationFile& cal, const diag::Grid& grid,
                                         const std::vector<std::string>& petsc_args = {});

}  // namespace granrt::continuum
