#pragma once
// The rough base (model.md §2): a frozen monolayer of small particles (diameters drawn
// from the small species' uniform polydispersity) with centres on the plane z = 0,
// placed at random in the periodic W x L plane with areal compacity
//   phi_a = sum_k pi r_k^2 / (W L)   (default 0.57).
// Random sequential placement jams near 0.547, so the discs are dropped at random with
// overlaps and then relaxed: overlapping pairs are pushed apart along their line of
// centres (Gauss–Seidel sweeps, periodic plane) until no overlap exceeds 1e-9 d.
// Grains are infinite-mass (never move); a flat frictional floor at z = 0 (moving
// particles only) catches grains falling through gaps.
#include <vector>

#include "granrt/dem/parameters.hpp"
#include "granrt/dem/rng.hpp"

namespace granrt::dem {

struct BaseGrain {
  double x, y, r;  ///< m
};

struct RoughBase {
  std::vector<BaseGrain> grains;
  double compacity = 0;  ///< achieved areal compacity
  int sweeps = 0;        ///< relaxation sweeps used
};

/// Build the base for W x L with the given target compacity. Throws RunError if the
/// relaxation does not remove the overlaps.
RoughBase build_rough_base(const DemParameters& p, Rng& rng);

}  // namespace granrt::dem
