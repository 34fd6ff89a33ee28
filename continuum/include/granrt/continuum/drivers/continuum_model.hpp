#pragma once
// The continuum model of a case, assembled once for every driver that integrates it
// (`granrt continuum`: drivers/continuum_run.hpp; `granrt channel`: channel/channel_run.hpp):
//
//   grid        continuum.nx x continuum.nz cells over W x H (continuum_grid)
//   calibration continuum.calibration (closures, packing, mu(I), viscosity)
//   base        the downslope base flow (continuum.base_flow), built when the mu(I) viscosity or a
//               shear-rate-driven closure needs it, or when the caller asks for it (the channel's
//               carrier speed v)
//   closures    w_s, D_x, D_z at the faces (transport/transport_coefficients.hpp)
//   flow        the transverse Stokes flow u(c) (stokes/transverse_flow.hpp)
//   problem     the TransportProblem handed to ImexIntegrator: closures + flow
//   imex        ImexOptions from [continuum] (rtol, atol, steps, coupling)
//   slab        distributed transport only: this rank's x-slab of columns (transport/column_slab.hpp);
//               the problem's closures and flow then work on the slab's extended grid, with a
//               column base flow of their own on it, and the Stokes grid is split in the same slabs
// Cost: building it is O(nx nz) plus the Stokes solver's set-up; the solves happen in the integrator.
// Use: ContinuumModel m(c, petsc_args); ImexIntegrator integ(m.problem, m.imex); integ.initialize(t0, c0);
#include <memory>
#include <string>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/continuum/stokes/transverse_flow.hpp"

namespace granrt::continuum {

class ContinuumModel {
 public:
  /// always_base: build the base flow even if no closure needs it; comm: the communicator of the
  /// Stokes solve (stokes/transverse_flow.hpp). Throws InputError.
  /// distribute_transport (with comm over P > 1 ranks; see transport_distributable): the transport
  /// distributed over the ranks of comm too.
  ContinuumModel(const Case& c, const std::vector<std::string>& petsc_args, bool always_base = false,
                 MPI_Comm comm = MPI_COMM_SELF, bool distribute_transport = false);
  /// Whether the transport of case c can be split over `ranks` ranks: the base flow is a column
  /// one (each column from its own concentration; the full 2D base flow is a global solve) and
  /// every rank gets at least the two columns of the ghost reach. Empty: yes; else why not.
  static std::string transport_not_distributable(const Case& c, int ranks);
  ContinuumModel(const ContinuumModel&) = delete;  // the problem's callbacks point into this object
  ContinuumModel& operator=(const ContinuumModel&) = delete;

  const diag::Grid grid;
  const CalibrationFile calibration;
  const Material material;
  const bool segregation, diffusion, constant_D, mu_I;
  /// The mu(I) viscosity or a shear-rate-driven closure uses the base flow.
  const bool need_base;
  /// Null unless need_base or always_base.
  const std::shared_ptr<const BaseFlow> base;
  const ImexOptions imex;
  /// Null unless the transport is distributed.
  const std::shared_ptr<const ColumnSlab> slab;
  /// Distributed transport with a base flow: the column base flow on the slab's extended grid.
  const std::shared_ptr<const BaseFlow> slab_base;
  /// The closures of the whole grid (diagnostics at output times; the problem's own when not
  /// distributed).
  std::shared_ptr<ClosureCoefficients> closures;
  TransverseFlow flow;
  TransportProblem problem;

 private:
  std::shared_ptr<ClosureCoefficients> slab_closures_;  // the problem's closures when distributed
};

}  // namespace granrt::continuum
