#pragma once
// The transverse (x–z) flow for a given concentration field:
//
//   1. base flow of every column (mu(I), lithostatic p)  -> eta(x, z), rho(c), v(x, z)
//   2. buoyancy force density  f_z = (rho(c) - <rho>) g_z,   g_z = -g cos(theta)
//      (the mean is removed: a uniform density only adds a hydrostatic pressure)
//   3. viscosity: eta_t = factor * eta_secant (model.viscosity = "mu_I"), or a constant
//   4. Stokes solve (StokesSolver, PETSc DMStag)      -> (u, w) on the MAC faces
//
// Distributed (a ColumnSlab given, `mpirun -n P granrt continuum`): solve_slab takes c on the rank's
// extended grid (its columns with ghost columns, transport/column_slab.hpp), computes the base flow,
// rho and eta of those columns only (the mean density is a sum over the ranks), solves with the
// Stokes grid split in the same slabs and returns the face velocities of the extended grid, ghost
// faces from the neighbours: no field is gathered and no array of the whole grid is allocated
// (slab_* below, stokes/stokes_solver.hpp solve_owned_columns), not at outputs either (output_flow,
// own_columns_output). solve() takes and returns whole fields (one process, a replicated transport).
//
// Density: model.density = "calibrated": rho = phi(c) (rho_s (1 - c) + rho_l c);
//          "linear": rho = density_small (1 - c) + density_large c (bulk densities).
#include <memory>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/transport/column_slab.hpp"
#include "granrt/continuum/transport/face_velocity.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/continuum/stokes/stokes_solver.hpp"

namespace granrt::continuum {

struct TransverseFlowStats {
  long solves = 0;
  long reused = 0;  ///< calls answered from the last solve (bitwise the same concentration)
  long iterations = 0;
  double seconds = 0;
};

/// The cell fields of one rank's own columns at an output (index (i - first) + columns k).
struct OwnColumnsOutput {
  std::vector<double> u_centre, w_centre;  ///< the flow at cell centres (m/s)
  std::vector<double> v;                   ///< the downslope base flow (m/s; zero without one)
  std::vector<double> eta;                 ///< the viscosity of the Stokes solve (Pa s)
  std::vector<double> top_normal_stress;   ///< sigma_zz at the lid, one per own column (stokes/dynamic_topography.hpp)
};

class TransverseFlow {
 public:
  /// comm: the communicator of the Stokes solve (MPI_COMM_SELF: one process; the world of a
  /// distributed `granrt continuum`: the solve spread over its ranks, the flow replicated on each).
  /// slab (and slab_base, the column base flow on the slab's extended grid when base is set): the
  /// Stokes grid split in the slab's columns over the slab's communicator, solve_slab available.
  TransverseFlow(const Case& c, const CalibrationFile& cal, const diag::Grid& g, std::shared_ptr<const BaseFlow> base,
                 const std::vector<std::string>& petsc_args, MPI_Comm comm = MPI_COMM_SELF,
                 std::shared_ptr<const ColumnSlab> slab = nullptr, std::shared_ptr<const BaseFlow> slab_base = nullptr);

  /// Solve for the velocity of concentration c; fills uw (faces) and keeps the last flow.
  void solve(const std::vector<double>& c, FaceVelocity& uw);
  /// Distributed: c on the slab's extended grid -> uw on the extended grid. Collective.
  void solve_slab(const std::vector<double>& c_extended, FaceVelocity& uw_extended);
  /// Distributed, at an output: the flow of the state whose own cells are c_owned (solve_slab's, or
  /// its last flow again), kept on each rank for its own columns: no field is gathered. Collective.
  void output_flow(const std::vector<double>& c_owned);
  /// Distributed, after output_flow: that flow's and state's fields on this rank's own columns
  /// (centre velocities, base flow, viscosity, the lid's normal stress). Local: the ghost faces
  /// came with the flow.
  void own_columns_output(OwnColumnsOutput& out) const;
  /// Distributed, after output_flow: its state and face velocities on the slab's extended grid.
  const std::vector<double>& output_state_extended() const { return output_c_ext_; }
  const FaceVelocity& output_face_velocity() const { return output_uw_; }
  /// Drop the Stokes solver's warm start and kept preconditioner (restart points: see StokesSolver::reset).
  void reset() {
    stokes_->reset();
    last_c_.clear();
    last_slab_c_.clear();
  }

  /// Bulk density rho(c) per cell (kg/m^3).
  void density(const std::vector<double>& c, std::vector<double>& rho) const;
  /// Viscosity per cell used by the last solve (Pa s).
  const std::vector<double>& viscosity() const { return eta_; }
  const StokesFlow& last_flow() const { return flow_; }
  const BaseFlowState& base_state() const { return base_state_; }
  bool has_base_flow() const { return static_cast<bool>(base_); }
  const TransverseFlowStats& stats() const { return stats_; }
  const StokesSolver& solver() const { return *stokes_; }
  double g_normal() const { return material_.g_normal(); }

 private:
  /// After solve_slab(c): the whole fields of that flow (gathered) and c's base flow and viscosity.
  void gather_slab_flow(const std::vector<double>& c);
  /// The whole-grid base flow (base_state_) and viscosity (eta_) of the whole field c.
  void whole_base_and_viscosity(const std::vector<double>& c);
  /// The Stokes viscosity of cell j of a base flow state (its grid's index).
  double viscosity_of(const BaseFlowState& s, size_t j) const {
    return constant_viscosity_ ? viscosity_value_ : viscosity_factor_ * s.eta[j];
  }

  diag::Grid grid_;
  Material material_;
  const CalibrationFile& cal_;
  std::shared_ptr<const BaseFlow> base_;
  bool constant_viscosity_;
  double viscosity_value_, viscosity_factor_;
  bool linear_density_;
  double density_small_, density_large_;
  std::unique_ptr<StokesSolver> stokes_;
  std::vector<double> eta_, rho_, buoyancy_;
  std::vector<double> last_c_;  // concentration of the last solve (empty: none)
  std::shared_ptr<const ColumnSlab> slab_;
  std::shared_ptr<const BaseFlow> slab_base_;
  std::vector<double> last_slab_c_, slab_rho_;  // owned concentration of the last solve_slab; scratch
  std::vector<double> slab_eta_, slab_buoyancy_;  // the Stokes fields of the own columns (see solve_slab)
  SlabStokesFlow slab_flow_;                      // the flow of the last solve_slab, own columns
  BaseFlowState slab_state_;
  std::vector<double> output_c_ext_;  // the state of the last flow_to_output_rank, extended grid
  FaceVelocity output_uw_;            // its flow, extended grid (ghost faces included)
  BaseFlowState base_state_;
  StokesFlow flow_;
  TransverseFlowStats stats_;
};

}  // namespace granrt::continuum
