#pragma once
// The base state of the linear stability analysis (model.md §5): the x-uniform column
// c0(z, t) of the continuum model without transverse flow,
//
//   dc0/dt + d/dz( w_s(c0, gammadot0, p0) c0 (1 - c0) ) = d/dz( D_z(c0, gammadot0) dc0/dz ),
//   zero flux at z = 0 and z = H,
//
// with gammadot0, p0 from the column mu(I) base flow recomputed from c0 at every RHS.
// It is solved with the continuum's own code: TransportOperator on a single column
// (nx = 1, nz = stability.base_nz uniform cells), ClosureCoefficients (same w_s, D, base flow)
// and the ARKODE IMEX integrator with the case's continuum.rtol/atol/max_dt/min_dt. The
// initial column is initial_concentration() of the case with noise and the sinusoidal
// perturbation removed (those are the perturbation, not the base state).
// So c0(z, t) is exactly the horizontal mean the continuum would evolve if no lateral
// structure grew. Cost: O(nz) per RHS, ~1 ms per simulated second at nz = 200.
#include <memory>
#include <vector>

#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt {
class Case;
}

namespace granrt::continuum::stability {

class BaseColumn {
 public:
  /// InputError for nz < 4; closures from `model` (built from the same case).
  BaseColumn(const Case& c, const ColumnModel& model, int nz);
  ~BaseColumn();
  BaseColumn(const BaseColumn&) = delete;
  BaseColumn& operator=(const BaseColumn&) = delete;

  /// Integrate to t (s, >= time()). RunError on integrator failure.
  void advance(double t);
  /// Restart from a stored state (t, cells), e.g. to re-integrate an interval more finely.
  void restart(double t, const std::vector<double>& c);
  double time() const { return t_; }
  const std::vector<double>& c() const { return c_; }  ///< cell values, bottom first
  const diag::Grid& grid() const { return grid_; }
  /// Segregation index of the column, solid-volume weighted with phi(c) of the calibration.
  double segregation_index() const;
  /// Large-grain volume per unit width, int c dz (m): conserved to round-off.
  double large_volume() const;

 private:
  const ColumnModel& model_;
  diag::Grid grid_;
  std::vector<double> c_;
  double t_ = 0;
  std::unique_ptr<ImexIntegrator> integrator_;  // null when nothing moves (no segregation, no diffusion)
};

}  // namespace granrt::continuum::stability
