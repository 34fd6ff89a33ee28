#pragma once
// Packing samples from the layer history, in flows that need not be steady.
//
// The packing is a local closure, phi(c, I) (packing_fit.hpp), so it can be measured where the
// continuum needs it: in segregating columns and in the instability runs before their onset,
// whose composition changes by tens of per cent over any window long enough to be "steady".
// The layers' phi comes from the exact sphere-slab overlap volumes (dem/layer_statistics.hpp),
// exact at the layer scale at every output, so no time average is needed to remove the
// centre-binning's alternation with the packing's layering.
//
// Samples: the outputs at from_s <= t <= until_s are cut into consecutive blocks of
// block_outputs; per block, its core layers (core_layers over the block) give one sample each:
//   c, I, phi   the block means (I with the pressure of SampleOptions::normal_stress_pressure),
//   phi_err     the standard deviation of the block's phi / sqrt(block_outputs): outputs
//               0.5 s apart are correlated, so this is a lower bound and the fit's chi2/dof
//               says by how much;
//   rho_star    the measured bulk density / rho_small (0 for single-species runs).
// Single-species runs (R_d = R_rho = 1) are the pure phase `pure_phase_c` (0 small, 1 large).
#include <limits>
#include <vector>

#include "granrt/calibration/dem_run_samples.hpp"
#include "granrt/calibration/packing_fit.hpp"

namespace granrt::calibration {

struct PackingSampleOptions {
  int block_outputs = 5;
  double from_s = 0;  ///< s
  double until_s = std::numeric_limits<double>::infinity();  ///< s
};

/// InputError naming the run when no block of block_outputs outputs lies in the window.
std::vector<PackingPoint> layer_packing_samples(const DemRunData& run, double pure_phase_c, const SampleOptions& opt,
                                                const PackingSampleOptions& popt = {});

}  // namespace granrt::calibration
