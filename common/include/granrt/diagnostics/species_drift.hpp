#pragma once
// The segregation drift measured where it happens: per cell of the field grid, the mean vertical
// displacement rate of the large and of the small grains over one output interval, each grain
// binned by the cell its centre was in at the start of the interval (t_{k-1}).
//
//   w_large(x, z) = sum_{large in cell} dz / (n_large dt),   w_small likewise,
//   w_s(x, z)     = w_large - w_small                       (m/s)
//
// is the local velocity of the large grains relative to the small ones, i.e. the prefactor w_s of
// the continuum's segregation flux F_seg = w_s c (1 - c) (segregation_velocity.hpp: w_l - w_sm =
// w_s). The transverse flow carries both species of a cell alike, so it cancels in w_s to the
// scale of a cell: unlike the layer-averaged drift (dem/layer_statistics.hpp), which after the
// onset mixes the rolls' convective flux into the segregation samples, this measure stays the
// segregation drift in plumes and rolls. A Fickian flux -D dc/dz moves no grain on average (it
// comes from more grains starting on one side), so w_s holds the drift alone; the spreading
// msd - mean^2 is the diffusion:
//
//   Dz_large(x, z) = sum_{large in cell} (dz - <dz>_cell)^2 / (2 (n_large - 1) dt),   Dz_small likewise (m^2/s)
//   Dx_large, Dx_small: the same with the cross-slope displacements dx
//
// the vertical and cross-slope self-diffusivities of each species (unbiased within-cell variance; 0 where a cell holds
// fewer than two grains of the species). It is the diffusive limit only when gammadot dt >> 1 (the
// ballistic start adds a constant to the msd: the apparent D then falls as dt grows; docs/calibration.md).
// The mixture's interdiffusivity follows from the two (Darken's relation, calibration/cell_drift_samples.hpp).
//
// Statistical weight of a cell: n_l n_s / (n_l + n_s) (the variance of a difference of two means
// of equally noisy displacements); a cell without one of the species has weight 0.
//
// The same measure for any engine that follows grains by identity over an interval (the built-in
// DEM's layer statistics hold the reference positions; a LAMMPS dump series with ids gives them too).
#include <vector>

#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/particle_frame.hpp"

namespace granrt::diag {

/// One grain over one interval: start position (x in [0, W) or any periodic image, z from the
/// bed, m), displacement (m, periodic wraps removed), species.
struct GrainDisplacement {
  double x0 = 0, z0 = 0, dx = 0, dz = 0;
  bool large = false;
};

struct SpeciesDrift {
  Field w_large, w_small;  ///< m/s; 0 where the cell holds no grain of the species
  Field n_large, n_small;  ///< grains binned in each cell
  Field Dz_large, Dz_small;  ///< m^2/s; within-cell variance of dz / (2 dt); 0 with fewer than 2 grains
  Field Dx_large, Dx_small;  ///< m^2/s; the same for dx
  double interval_s = 0;
};

/// Bin `grains` on `grid` (x periodic with grid.W; grains starting outside 0 <= z < grid.H are
/// left out). interval_s <= 0 (no interval yet) gives all-zero fields. Throws std::invalid_argument
/// for an empty grid.
SpeciesDrift species_drift(const std::vector<GrainDisplacement>& grains, const Grid& grid, double interval_s);

/// The displacements between two frames of the same grains in the same order (a LAMMPS dump
/// series sorted by id): x by the minimum image over the period W (a grain moves far less than
/// W / 2 in one output interval), z as it is; base grains (species 2) left out. Throws
/// std::invalid_argument when the frames hold different numbers or species of grains.
std::vector<GrainDisplacement> frame_displacements(const ParticleFrame& before, const ParticleFrame& after, double W);

/// w_s = w_large - w_small of one cell, and its weight n_l n_s / (n_l + n_s) (0: undefined).
struct CellDrift {
  double w_s = 0, weight = 0;
};
CellDrift relative_drift(const SpeciesDrift& d, int i, int k);

}  // namespace granrt::diag
