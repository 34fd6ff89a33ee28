#pragma once
// Time integration of the concentration equation with SUNDIALS ARKODE (ARKStep IMEX):
//
//   dc/dt = f_E(c, t) + f_I(c, t)
//   f_E = -div(c u) - d/dz(w_s c (1 - c)) + s(t)   explicit (advection, segregation, optional source)
//   f_I = div(D grad c)                            implicit (diffusion)
//
// Method: additive Runge-Kutta ARK3(2)4L[2]SA (Kennedy & Carpenter 2003; order 3,
// embedded order 2) by default, ARK4(3)6L[2]SA selectable. Without diffusion the
// problem is explicit only and uses SSPRK(3,3) (Shu & Osher 1988) with the embedded
// SSPRK(2,2): strong-stability preserving, so the forward-Euler bound 0 <= c <= 1
// carries over exactly under the CFL limit.
// Bounds with diffusion: the ARK tableaux are not SSP (negative explicit
// coefficients) and no IMEX RK of order > 1 is unconditionally positivity preserving,
// so 0 <= c <= 1 then holds to the temporal error (measured ~1e-8 on a sharp front at
// rtol 1e-4; tests/continuum/test_transport_properties.cpp), never by clipping. Adaptive step from
// rtol/atol (continuum.rtol, continuum.atol), bounded by continuum.max_dt and by the
// explicit CFL limit of TransportOperator::explicit_stable_dt (ARKStepSetStabilityFn),
// so the adaptive controller never steps beyond the bound-preserving limit of the
// advection/segregation part. A step collapsing below continuum.min_dt is a RunError
// naming the time and the reason.
//
// Implicit stages: Newton (ARKODE default) with SPGMR (matrix-free, difference-
// quotient Jacobian-vector products) left-preconditioned by the approximate-
// factorisation line solver of transport/diffusion_preconditioner.hpp. When the diffusivities
// do not depend on c, ARKODE is told the implicit part is linear (one Newton step).
//
// Conservation: ARKODE forms y_{n+1} = y_n + h sum_j (b^E_j f_E(Y_j) + b^I_j f_I(Y_j))
// from RHS evaluations (the implicit RHS is not deduced from the stage equation),
// and every f sums to zero over the cells, so the large-grain volume is conserved to
// round-off whatever the Newton/GMRES tolerances.
//
// Rate weight (TransportProblem::rate_weight, per cell, empty = 1): the integrator then solves
//   dc/dtau = omega (f_E + f_I)
// in the variable tau (the steady channel: tau = y along the flow, omega = 1/v(x, z) in s/m,
// channel/channel_carrier.hpp). Every option with the dimension of time (max_dt, min_dt, fixed_dt,
// initial_dt) is then in tau units. The conserved quantity becomes sum c / omega (the channel's
// mass flux sum v c dx dz): y_{n+1} - y_n = h omega sum_j b_j f_j with sum_cells f_j = 0.
//
// Coupling with the transverse flow: the velocity callback
//   void(const std::vector<double>& c, double t, FaceVelocity& uw)
// is called
//   every_rhs (default): at every explicit RHS evaluation, with the stage value of c.
//     u = U(c) is an algebraic function of c (instantaneous Stokes), so f_E(c) is a
//     genuine function of the state and the ARK scheme keeps its order (3). Cost: one
//     Stokes solve per explicit stage (4 per step for ARK3(2)4L).
//   per_step: once per accepted step, at its end (and at the start), the velocity is
//     frozen during the next step (lagged coupling, first order in time, one Stokes solve
//     per step). The velocity is only evaluated at c values that were accepted.
//
// Distributed transport (TransportProblem::slab set, `mpirun -n P granrt continuum`): each rank owns
// an x-slab of cell columns (transport/column_slab.hpp) and the state is a SUNDIALS parallel N_Vector
// of the owned cells (index (i - first) + columns k), so ARKODE's norms, the GMRES dot products and
// the step-size decisions are reductions over all ranks and every rank takes the same steps. Each
// callback works on the rank's extended grid: the owned columns with two ghost columns each side,
// exchanged with the neighbouring ranks before every evaluation; the coefficient and velocity
// callbacks then receive c on that extended grid and fill coefficients and face velocities on it
// (ghost faces included: the MUSCL fluxes of the owned cells read them). The CFL bound is the
// minimum over the ranks of the bound of their owned cells. The diffusion preconditioner solves its
// z-lines on the own columns and its periodic x-lines on whole rows after a transpose
// (transport/diffusion_preconditioner.hpp): it is the serial preconditioner, so the Newton and GMRES
// iterates are the serial run's up to the order of the sums in the global reductions. No source
// and no rate weight in this mode.
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granrt/continuum/transport/column_slab.hpp"
#include "granrt/continuum/transport/face_velocity.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/continuum/transport/transport_operator.hpp"

namespace granrt {
class Case;
}

namespace granrt::continuum {

using VelocityFn = std::function<void(const std::vector<double>& c, double t, FaceVelocity& uw)>;
using SourceFn = std::function<void(double t, std::vector<double>& s)>;  ///< adds s (1/s) per cell

enum class ImexMethod { ark324, ark436 };
enum class VelocityCoupling { every_rhs, per_step };

struct ImexOptions {
  double rtol = 1e-4;     ///< continuum.rtol
  double atol = 1e-7;     ///< continuum.atol
  double max_dt = 0.5;    ///< continuum.max_dt, s
  double min_dt = 1e-10;  ///< continuum.min_dt, s
  double initial_dt = 0.0;///< 0: ARKODE's estimate
  double cfl = 0.45;      ///< fraction of the explicit bound-preserving limit (<= 0.5)
  double fixed_dt = 0.0;  ///< > 0: fixed steps of this size (verification; no error control, no CFL)
  long max_steps = 10000000;
  int gmres_max_krylov = 20;
  ImexMethod method = ImexMethod::ark324;
  VelocityCoupling coupling = VelocityCoupling::every_rhs;
  /// rtol, atol, max_dt, min_dt from [continuum].
  static ImexOptions from_case(const Case& c);
};

/// Everything that defines the transport problem.
struct TransportProblem {
  diag::Grid grid;
  Limiter limiter = Limiter::koren;
  CoefficientFn coefficients;            ///< required
  bool coefficients_depend_on_c = true;  ///< false: implicit part linear in c
  bool diffusion = true;                 ///< false: explicit-only (ERK part of the pair)
  VelocityFn velocity;                   ///< empty: no transverse flow
  SourceFn source;                       ///< empty: no source (manufactured solutions only)
  /// Per-cell rate weight omega > 0 (cells; empty: 1): dc/dtau = omega (f_E + f_I), see above.
  std::vector<double> rate_weight;
  /// Set: the transport distributed over the slab's ranks (see above); the callbacks then see the
  /// rank's extended grid. Null: one process holds the whole grid.
  std::shared_ptr<const ColumnSlab> slab;
};

struct IntegratorStats {
  long steps = 0, attempts = 0, error_test_fails = 0;
  long fe_evals = 0, fi_evals = 0, newton_iters = 0, linear_iters = 0, prec_solves = 0;
  long velocity_evals = 0;
  double last_dt = 0.0;
};

class ImexIntegrator {
 public:
  ImexIntegrator(TransportProblem problem, ImexOptions options);
  ~ImexIntegrator();
  ImexIntegrator(const ImexIntegrator&) = delete;
  ImexIntegrator& operator=(const ImexIntegrator&) = delete;

  /// Start at t0 from c0 (cells, index i + nx k: the whole grid, also when distributed).
  /// InputError for a wrong size or non-finite value.
  void initialize(double t0, const std::vector<double>& c0);
  /// Start at t0 from this process's part of the state (what state() returns: its slab's owned
  /// cells when distributed, the whole grid otherwise), e.g. another integrator's state at a
  /// restart point, so that no rank needs the whole field for it.
  void initialize_local(double t0, const std::vector<double>& c_local);
  /// Integrate to t_out exactly (stop time, no interpolation). Throws RunError with the time
  /// and the reason on failure (step below min_dt, solver failure, NaN, callback error).
  void advance(double t_out);

  double time() const { return t_; }
  /// The state this process holds: the whole grid, or its slab's owned cells when distributed.
  const std::vector<double>& state() const { return c_; }
  /// The whole field (index i + nx k) on every rank: gathered from the slabs when distributed
  /// (collective; for output and checkpoint times), else state().
  std::vector<double> whole_state() const;
  /// The whole field on the output rank only (the slab's rank 0; the other ranks get an empty
  /// vector) when distributed, else state(). Collective; for the checkpoint the output rank writes
  /// alone when it fails alone (the outputs and the other checkpoints use each rank's state()).
  std::vector<double> output_state() const;
  /// Length of this process's part of the ARKODE state vector (the owned cells when distributed).
  long local_length() const;
  /// Velocity last given to the explicit RHS (m/s); on the extended grid when distributed.
  const FaceVelocity& velocity() const { return uw_; }
  IntegratorStats stats() const;
  const TransportOperator& transport() const { return op_; }

 private:
  struct Impl;
  friend struct Impl;
  TransportProblem pb_;
  ImexOptions opt_;
  TransportOperator op_;
  std::optional<TransportOperator> slab_op_;  // on the slab's extended grid when distributed
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
  std::vector<double> c_;
  FaceVelocity uw_;
};

}  // namespace granrt::continuum
