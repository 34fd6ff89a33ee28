#pragma once
// Coarse-graining of particle data to the x–z grid, averaged over y.
//
// Each particle spreads its weight (e.g. solid volume, or volume x velocity)
// with a Gaussian of width `sigma` (m) in x (periodic) and z. The kernel is
// integrated exactly over each cell (error functions) and renormalised so that
// every particle deposits exactly its weight: the grid total equals the particle
// total to round-off (mass-conserving). In z the part of the kernel outside
// [0, H] is folded back (mirror) — no weight is lost at the walls.
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

struct ParticleSample {
  double x, z;     ///< position (m); x is wrapped into [0, W)
  double weight;   ///< deposited quantity (e.g. volume in m^3)
};

/// Sum of kernel-weighted `weight` per cell, divided by the cell volume
/// dx dz L (L = box length along y, m): a density per unit volume.
Field coarse_grain(const Grid& g, const std::vector<ParticleSample>& p, double sigma, double L);

/// Solid fraction phi and large-particle concentration c from particles.
struct PhaseFields {
  Field phi;  ///< solid volume fraction
  Field c;    ///< large-particle volume fraction of the solids (0 where phi ~ 0)
};
PhaseFields coarse_grain_phases(const Grid& g, const std::vector<double>& x, const std::vector<double>& z,
                                const std::vector<double>& volume, const std::vector<bool>& is_large,
                                double sigma, double L);

}  // namespace granrt::diag
