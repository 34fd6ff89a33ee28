#pragma once
// Segregation samples from the per-cell species drift of a DEM or LAMMPS run's field snapshots
// (diagnostics/species_drift.hpp): the segregation law measured in the flow it must predict —
// in plumes and rolls after the onset as well as in the layered flow before it. The layer
// history's drift (dem_run_samples.hpp) averages over x and so, once the bands form, mixes the
// rolls' convective flux into the samples; the cell drift w_s = w_large - w_small does not.
//
// Cells: every snapshot k at from_s <= t_k <= until_s that holds the drift of the interval
// (t_{k-1}, t_k] and whose previous output k-1 is read (the state the grains started in: binning
// by the end state would select cells by the displacements measured); cells in the core of their
// column in that state, base_margin d <= z <= h(x) - surface_margin d_l (h the free surface of its
// phi, free_surface.hpp), with both species (weight W = n_l n_s / (n_l + n_s) > 0). Per cell, from
// the start state: c, the shear rate |dv/dz| (central differences of the coarse-grained downslope
// velocity in the column), the pressure sigma_zz (or p = trace / 3, SampleOptions); and w_s.
//
// Samples: the cells grouped by (block of block_snapshots consecutive snapshots, row, c bin of
// width c_bin); per group with at least min_cells cells the W-weighted means of c, gammadot, p and
// w_s, and
//     w_rel = (1 - c) <w_s>_W,   w_err = (1 - c) sqrt(sigma^2 / sum W),
//     sigma^2 = sum W (w_s - <w_s>_W)^2 / (cells - 1)
// (the per-grain noise of a cell of weight W is sigma^2 / W; the scatter also holds any real spread
// of w_s inside the group, so the error is conservative). c outside (c_min, 1 - c_min) or a zero
// shear rate: no sample.
//
// Diffusion samples (cell_diffusion_samples): the same cells and groups, from the per-cell
// displacement variance of each species (Dz_*, Dx_*: diagnostics/species_drift.hpp), each species
// about its own cell mean and pooled as the layer samples are (dem_run_samples.cpp),
//     var = sum_cells sum_species 2 dt D (n - 1) / sum (n - 1),   nu = sum (n - 1),
// at the group's W-weighted mean shear rate and d_bar(c): the input of fit_kappa
// (diffusivity_fit.hpp), lag dt = the output spacing. In the rolls the layer variance also holds
// the spread of the transverse velocity across x; the cell variance does not.
#include <limits>
#include <string>
#include <vector>

#include "granrt/calibration/diffusivity_fit.hpp"
#include "granrt/calibration/segregation_fit.hpp"
#include "granrt/continuum/closures/material.hpp"

namespace granrt::calibration {

struct CellSampleOptions {
  double from_s = 0, until_s = std::numeric_limits<double>::infinity();
  int block_snapshots = 5;
  double c_bin = 0.1;
  int min_cells = 8;
  double base_margin = 2.0;     ///< d_small
  double surface_margin = 1.5;  ///< d_large
  double c_min = 0.02;
  bool normal_stress_pressure = true;
};

/// The samples of one run directory (its material `m`, flow depth H_nominal in m). Empty when no
/// snapshot in the window carries the drift fields. InputError for a damaged snapshot.
std::vector<SegregationSample> cell_drift_samples(const std::string& run_dir, const continuum::Material& m,
                                                  double H_nominal, const CellSampleOptions& o = {});

struct CellDiffusionSamples {
  std::vector<DisplacementSample> x, z;
  /// The species' own diffusivities, pooled over all the samples' cells (m^2/s; 0 when none):
  /// the mixture samples above are number-weighted, so mostly the small grains'.
  double Dz_large = 0, Dz_small = 0, Dx_large = 0, Dx_small = 0;
};

/// The diffusion samples of one run directory; empty when no snapshot in the window carries the
/// variance fields (Dz_large, Dz_small, Dx_large, Dx_small). InputError for a damaged snapshot.
CellDiffusionSamples cell_diffusion_samples(const std::string& run_dir, const continuum::Material& m,
                                            double H_nominal, const CellSampleOptions& o = {});

}  // namespace granrt::calibration
