// The diagnostics of a recorded state from each rank's own columns (drivers/output_diagnostics.hpp).
#include "granrt/continuum/drivers/output_diagnostics.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "granrt/continuum/drivers/slab_rolls.hpp"
#include "granrt/continuum/stokes/dynamic_topography.hpp"
#include "granrt/diagnostics/profiles.hpp"
#include "granrt/diagnostics/segregation.hpp"

namespace granrt::continuum {

namespace {

// The sums of a state over its cells: one reduction for all of them.
struct CellSums {
  diag::SpeciesMoments moments;
  diag::TransverseSums speed;
  double large_volume = 0, rho_top = 0, mass = 0, momentum = 0;
  double c_min = std::numeric_limits<double>::infinity(), c_max = -std::numeric_limits<double>::infinity();
};

CellSums cell_sums(const OwnColumnsState& s, int nx) {
  const diag::Grid& b = s.c.grid;
  CellSums m;
  m.moments = diag::species_moments(s.c, &s.phi);
  m.speed = diag::transverse_sums(s.u, s.w);
  m.large_volume = s.large_volume;
  for (int i = 0; i < b.nx; ++i) m.rho_top += s.rho(i, b.nz - 1) / nx;  // the mean over the whole width
  if (s.has_base_flow)
    for (size_t j = 0; j < b.size(); ++j) {
      m.mass += s.rho.v[j];
      m.momentum += s.rho.v[j] * s.v.v[j];
    }
  const auto [lo, hi] = std::minmax_element(s.c.v.begin(), s.c.v.end());
  m.c_min = *lo;
  m.c_max = *hi;
  return m;
}

// The sums of every rank added on the output rank (the minima and maxima taken there).
void reduce_to_output_rank(CellSums& m, FluxRowSums& flux, const ColumnSlab& slab) {
  std::vector<double> sums = {m.moments.vl, m.moments.vs, m.moments.zl, m.moments.zs, m.speed.sum_sq, m.speed.cells,
                              m.large_volume, m.rho_top, m.mass, m.momentum};
  for (const auto* row : {&flux.advective, &flux.segregation, &flux.diffusive}) sums.insert(sums.end(), row->begin(), row->end());
  std::vector<double> extremes = {m.c_min, -m.c_max, -m.speed.max_speed};
  const bool root = slab.is_output_rank();
  MPI_Reduce(root ? MPI_IN_PLACE : sums.data(), sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM,
             ColumnSlab::kOutputRank, slab.comm());
  MPI_Reduce(root ? MPI_IN_PLACE : extremes.data(), extremes.data(), 3, MPI_DOUBLE, MPI_MIN, ColumnSlab::kOutputRank,
             slab.comm());
  m.moments = {sums[0], sums[1], sums[2], sums[3]};
  m.speed.sum_sq = sums[4];
  m.speed.cells = sums[5];
  m.large_volume = sums[6];
  m.rho_top = sums[7];
  m.mass = sums[8];
  m.momentum = sums[9];
  size_t q = 10;
  for (auto* row : {&flux.advective, &flux.segregation, &flux.diffusive})
    for (double& x : *row) x = sums[q++];
  m.c_min = extremes[0];
  m.c_max = -extremes[1];
  m.speed.max_speed = -extremes[2];
}

}  // namespace

OutputDiagnostics output_diagnostics(const OwnColumnsState& own, const diag::Grid& g, const ColumnSlab* slab,
                                     double g_normal) {
  CellSums m = cell_sums(own, g.nx);
  FluxRowSums flux = own.flux;
  std::vector<double> c_bar = diag::depth_average(own.c, &own.phi), sigma = own.top_normal_stress;
  diag::RollReport rolls;
  if (slab) {
    reduce_to_output_rank(m, flux, *slab);
    std::vector<double> whole;
    slab->gather_to_output_rank(c_bar.data(), 1, whole);
    c_bar.swap(whole);
    slab->gather_to_output_rank(sigma.data(), 1, whole);
    sigma.swap(whole);
    rolls = slab_rolls(own.u, own.w, *slab);
    if (!slab->is_output_rank()) return {};
  } else {
    rolls = diag::find_rolls(own.u, own.w);
  }
  OutputDiagnostics d;
  d.si = m.moments.index(g.H);
  d.c_bar = std::move(c_bar);
  d.lateral_rms = diag::lateral_rms(d.c_bar);
  const diag::TransverseStats ts = diag::transverse_stats(m.speed);
  d.vrms = ts.vrms;
  d.max_speed = ts.max_speed;
  d.mean_downslope_speed = own.has_base_flow ? m.momentum / m.mass : 0.0;  // mass-weighted, as for the DEM
  d.c_min = m.c_min;
  d.c_max = m.c_max;
  d.large_volume = m.large_volume;
  d.rolls = std::move(rolls);
  // Surface deflection: from the lid's normal stress; its correlation with c_bar and the band dip
  // (diagnostics/free_surface.hpp, the same measure as the DEM's free surface) tell whether the
  // surface dips over large-particle bands (negative).
  d.surface_height = topography_of_normal_stress(std::move(sigma), m.rho_top, g_normal);
  for (double& x : d.surface_height) x += g.H;  // the height of the surface above the bed
  d.surface = diag::surface_over_bands(d.surface_height, d.c_bar);
  d.flux = flux_balance_of_rows(flux, g.nx, g.dz());
  return d;
}

}  // namespace granrt::continuum
