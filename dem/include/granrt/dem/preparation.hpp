#pragma once
// Preparation of the initial bed (model.md §2): random non-overlapping placement, then
// settling under untilted gravity (done by the engine), then tilting gravity by theta.
//
// Solid volumes: V = solid_fraction W L H in total, a fraction large_fraction of it
// large (0.5 = equal solid volume of each species); diameters uniform in
// [1 - p, 1 + p] x nominal per species. Particles are placed by random sequential
// insertion at the solid fraction placement_fraction:
//   two_layer   — the small particles in a lower slab, the large in a slab above it;
//   homogeneous — both species in one slab at random (large inserted first).
// The slab starts just above the base (no overlap with it); when insertion stalls the
// slab grows upward. Everything is drawn from the seeded Rng.
#include <cstdint>
#include <vector>

#include "granrt/dem/parameters.hpp"
#include "granrt/dem/rng.hpp"

namespace granrt::dem {

struct PlacedGrain {
  std::int8_t species;
  double r, x, y, z;  ///< m
};

/// Random non-overlapping placement above z_bottom (m): every grain has z - r >= z_bottom.
std::vector<PlacedGrain> random_placement(const DemParameters& p, Rng& rng, double z_bottom);

/// Gravity vector of the tilted slope: g (0, sin theta, -cos theta) (m/s^2).
std::array<double, 3> slope_gravity(double g, double theta);

}  // namespace granrt::dem
