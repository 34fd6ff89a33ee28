// Transverse flow: concentration -> density, viscosity -> Stokes velocity.
#include "granrt/continuum/stokes/transverse_flow.hpp"

#include <numeric>
#include <stdexcept>

#include "granrt/continuum/stokes/dynamic_topography.hpp"
#include "granrt/errors.hpp"
#include "granrt/fault_injection.hpp"

namespace granrt::continuum {

TransverseFlow::TransverseFlow(const Case& c, const CalibrationFile& cal, const diag::Grid& g,
                               std::shared_ptr<const BaseFlow> base, const std::vector<std::string>& petsc_args,
                               MPI_Comm comm, std::shared_ptr<const ColumnSlab> slab,
                               std::shared_ptr<const BaseFlow> slab_base)
    : grid_(g), material_(Material::from_case(c)), cal_(cal), base_(std::move(base)), slab_(std::move(slab)),
      slab_base_(std::move(slab_base)) {
  if (slab_ && base_ && !slab_base_) throw std::logic_error("TransverseFlow: a slab needs the slab's base flow");
  constant_viscosity_ = c.str("continuum.model.viscosity") == "constant";
  viscosity_value_ = c.real("continuum.model.viscosity_value");
  viscosity_factor_ = cal.viscosity.factor;
  linear_density_ = c.str("continuum.model.density") == "linear";
  density_small_ = c.real("continuum.model.density_small");
  density_large_ = c.real("continuum.model.density_large");
  if (!constant_viscosity_ && !base_)
    throw std::logic_error("TransverseFlow: mu(I) viscosity needs a base flow");
  StaggeredGrid sg;
  sg.nx = g.nx;
  sg.nz = g.nz;
  sg.width = g.W;
  sg.height = g.H;
  sg.validate();
  StokesSolverOptions so;
  so.bottom = parse_wall_bc(c.str("continuum.bottom_bc"), "continuum.bottom_bc");
  so.top = parse_wall_bc(c.str("continuum.top_bc"), "continuum.top_bc");
  so.type = parse_stokes_solver_type(c.str("continuum.stokes_solver"), "continuum.stokes_solver");
  so.petsc_args = petsc_args;
  so.comm = comm;
  if (slab_) {
    so.comm = slab_->comm();
    so.columns_per_rank = slab_->columns_per_rank();
  }
  // With the LU factorisation kept across solves (stokes/stokes_solver.hpp) the direct path is the cheaper one
  // up to the demo grid: 128 x 32 cells, self-induced case to t = 10 s, 263 solves: direct 4.5 s CPU,
  // iterative 7.5 s CPU (docs/performance-continuum.md).
  so.auto_direct_max_cells = 128 * 32;
  stokes_ = std::make_unique<StokesSolver>(sg, so);
  // The whole-grid fields (eta_, rho_, buoyancy_, flow_, base_state_) are allocated by the first
  // solve of a whole field: a distributed run's ranks other than the output rank never make one.
}

void TransverseFlow::density(const std::vector<double>& c, std::vector<double>& rho) const {
  rho.resize(c.size());
  for (size_t j = 0; j < c.size(); ++j)
    rho[j] = linear_density_ ? density_small_ * (1.0 - c[j]) + density_large_ * c[j]
                             : cal_.packing.bulk_density(c[j], material_);
}

void TransverseFlow::solve(const std::vector<double>& c, FaceVelocity& uw) {
  // The velocity is a function of c alone: a call with bitwise the same c (the state recorded at an
  // output and then the first stage of the next step; a retried step; the integrator's start) gets the
  // last flow again instead of a new solve.
  if (!last_c_.empty() && c == last_c_) {
    ++stats_.reused;
    if (uw.u.size() != flow_.u.size()) uw = FaceVelocity(grid_);
    uw.u = flow_.u;
    uw.w = flow_.w;
    return;
  }
  if (slab_ && last_c_.empty() && !last_slab_c_.empty()) {
    // The same c as the last distributed solve on every rank (the state recorded at an output is the
    // last stage's): its flow, gathered from the own columns, as one process would reuse its last flow.
    std::vector<double> owned(slab_->owned_cells());
    slab_->scatter_from_whole(c, grid_.nz, owned.data());
    int same = owned == last_slab_c_ ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, slab_->comm());
    if (same) {
      gather_slab_flow(c);
      ++stats_.reused;
      if (uw.u.size() != flow_.u.size()) uw = FaceVelocity(grid_);
      uw.u = flow_.u;
      uw.w = flow_.w;
      return;
    }
  }
  last_slab_c_.clear();  // flow_ is about to hold the whole fields
  whole_base_and_viscosity(c);
  buoyancy_.resize(grid_.size());
  density(c, rho_);
  const double mean = std::accumulate(rho_.begin(), rho_.end(), 0.0) / static_cast<double>(rho_.size());
  const double g_z = -material_.g_normal();
  for (size_t j = 0; j < rho_.size(); ++j) buoyancy_[j] = (rho_[j] - mean) * g_z;
  stokes_->solve(eta_, buoyancy_, flow_);
  const auto& rep = stokes_->last_report();
  ++stats_.solves;
  stats_.iterations += rep.iterations;
  stats_.seconds += rep.seconds;
  last_c_ = c;
  if (slab_) {
    // flow_ holds the whole fields of c, own columns included: a solve_slab of the same c (the
    // first stage after an output) can use them as the serial run uses its last flow.
    last_slab_c_.resize(slab_->owned_cells());
    slab_->scatter_from_whole(c, grid_.nz, last_slab_c_.data());
    slab_flow_.first = slab_->first();
    slab_flow_.columns = slab_->columns();
    slab_flow_.u.resize(slab_->owned_cells());
    slab_flow_.w.resize(static_cast<size_t>(slab_->columns()) * (grid_.nz + 1));
    slab_flow_.p.resize(slab_->owned_cells());
    slab_->scatter_from_whole(flow_.u, grid_.nz, slab_flow_.u.data());
    slab_->scatter_from_whole(flow_.w, grid_.nz + 1, slab_flow_.w.data());
    slab_->scatter_from_whole(flow_.p, grid_.nz, slab_flow_.p.data());
  }
  if (uw.u.size() != flow_.u.size()) uw = FaceVelocity(grid_);
  uw.u = flow_.u;
  uw.w = flow_.w;
}

void TransverseFlow::whole_base_and_viscosity(const std::vector<double>& c) {
  // Column by column, so the same on the whole grid as on the slabs' extended grids.
  if (base_) base_->compute(c, base_state_);
  eta_.resize(grid_.size());
  for (size_t j = 0; j < eta_.size(); ++j) eta_[j] = viscosity_of(base_state_, j);
}

void TransverseFlow::gather_slab_flow(const std::vector<double>& c) {
  const ColumnSlab& sl = *slab_;
  const int nz = grid_.nz;
  flow_.grid = stokes_->grid();
  sl.gather(slab_flow_.u.data(), nz, flow_.u);
  sl.gather(slab_flow_.w.data(), nz + 1, flow_.w);
  sl.gather(slab_flow_.p.data(), nz, flow_.p);
  whole_base_and_viscosity(c);
  last_c_ = c;
}

void TransverseFlow::output_flow(const std::vector<double>& c_owned) {
  if (!slab_) throw std::logic_error("TransverseFlow::output_flow without a slab");
  slab_->extend(c_owned.data(), grid_.nz, output_c_ext_);
  solve_slab(output_c_ext_, output_uw_);
}

void TransverseFlow::own_columns_output(OwnColumnsOutput& out) const {
  if (!slab_ || output_c_ext_.empty()) throw std::logic_error("TransverseFlow::own_columns_output before output_flow");
  const ColumnSlab& sl = *slab_;
  const diag::Grid& ge = sl.extended_grid();
  const int nz = grid_.nz, g0 = sl.ghost(), mx = sl.columns();
  // The base flow column by column, as whole_base_and_viscosity on the whole grid.
  BaseFlowState state;
  if (slab_base_) slab_base_->compute(output_c_ext_, state);
  const size_t n = sl.owned_cells();
  out.u_centre.resize(n);
  out.w_centre.resize(n);
  out.v.assign(n, 0.0);
  out.eta.resize(n);
  for (int k = 0; k < nz; ++k)
    for (int c = 0; c < mx; ++c) {
      const size_t j = static_cast<size_t>(c) + static_cast<size_t>(mx) * k, je = ge.index(c + g0, k);
      // As StokesFlow::centre_velocity: the x-face right of the last own column is a ghost face.
      out.u_centre[j] = 0.5 * (output_uw_.u[je] + output_uw_.u[ge.index(c + g0 + 1, k)]);
      out.w_centre[j] = 0.5 * (output_uw_.w[je] + output_uw_.w[ge.index(c + g0, k + 1)]);
      if (base_) out.v[j] = state.v[je];
      out.eta[j] = viscosity_of(state, je);
    }
  // The lid's normal stress is column-local: the own columns' pressure and w faces as a flow of
  // their own (index c + columns k, the StaggeredGrid layout of mx columns).
  StokesFlow own;
  own.grid = stokes_->grid();
  own.grid.nx = mx;
  own.grid.width = ge.dx() * mx;
  own.p = slab_flow_.p;
  own.w = slab_flow_.w;
  out.top_normal_stress = top_normal_stress(own, out.eta);
}

void TransverseFlow::solve_slab(const std::vector<double>& c_ext, FaceVelocity& uw) {
  if (!slab_) throw std::logic_error("TransverseFlow::solve_slab without a slab");
  fault_point("stokes.slab_solve");
  const ColumnSlab& sl = *slab_;
  const diag::Grid& ge = sl.extended_grid();
  const int nz = grid_.nz, g0 = sl.ghost(), mx = sl.columns();
  if (c_ext.size() != ge.size()) throw std::logic_error("TransverseFlow::solve_slab: c is not on the extended grid");
  // As solve(): the same concentration on every rank's columns gets the last flow again (decided
  // alike on all ranks, since the solve is collective).
  std::vector<double> owned(sl.owned_cells());
  sl.restrict_to_owned(c_ext, nz, owned.data());
  int same = !last_slab_c_.empty() && owned == last_slab_c_ ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, sl.comm());
  if (!same) {
    if (slab_base_) slab_base_->compute(c_ext, slab_state_);
    density(c_ext, slab_rho_);
    double sum = 0.0;
    for (int k = 0; k < nz; ++k)
      for (int c = 0; c < mx; ++c) sum += slab_rho_[ge.index(c + g0, k)];
    MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, sl.comm());
    const double mean = sum / static_cast<double>(grid_.size());
    const double g_z = -material_.g_normal();
    // The buoyancy of the own columns; the viscosity of the own columns and one each side (the
    // Stokes rows of the own columns read them): slab-local, index c + columns k.
    const std::size_t wx = static_cast<std::size_t>(mx) + 2;
    slab_buoyancy_.resize(static_cast<std::size_t>(mx) * nz);
    slab_eta_.resize(wx * nz);
    for (int k = 0; k < nz; ++k)
      for (int c = -1; c <= mx; ++c) {
        const size_t je = ge.index(c + g0, k);
        if (c >= 0 && c < mx) slab_buoyancy_[static_cast<size_t>(c) + static_cast<size_t>(mx) * k] = (slab_rho_[je] - mean) * g_z;
        slab_eta_[static_cast<size_t>(c + 1) + wx * k] = viscosity_of(slab_state_, je);
      }
    stokes_->solve_owned_columns(slab_eta_, slab_buoyancy_, slab_flow_);
    const auto& rep = stokes_->last_report();
    ++stats_.solves;
    stats_.iterations += rep.iterations;
    stats_.seconds += rep.seconds;
    last_slab_c_ = std::move(owned);
    last_c_.clear();  // flow_ no longer holds this flow
  } else {
    ++stats_.reused;
  }
  if (uw.u.size() != ge.size() || uw.w.size() != ge.size() + ge.nx) uw = FaceVelocity(ge);
  for (int k = 0; k < nz; ++k)
    for (int c = 0; c < mx; ++c) uw.u[ge.index(c + g0, k)] = slab_flow_.u[static_cast<size_t>(c) + static_cast<size_t>(mx) * k];
  for (int k = 0; k <= nz; ++k)
    for (int c = 0; c < mx; ++c)
      uw.w[static_cast<size_t>(c + g0) + static_cast<size_t>(ge.nx) * k] =
          slab_flow_.w[static_cast<size_t>(c) + static_cast<size_t>(mx) * k];
  sl.fill_ghosts(uw.u, nz);
  sl.fill_ghosts(uw.w, nz + 1);
}

}  // namespace granrt::continuum
