#pragma once
// Particle species of the DEM. The codes match granrt::ParticleSnapshot:
//   0 small (reference species, diameter d, density rho)
//   1 large (diameter R_d d, density R_rho rho)
//   2 base  (small particles of the frozen rough base: infinite mass, never move)
#include <cstdint>

namespace granrt::dem {

enum Species : std::int8_t { kSmall = 0, kLarge = 1, kBase = 2 };
inline constexpr int kNumSpecies = 3;

/// Nominal size and density of one species (SI units: m, kg/m^3).
struct SpeciesProperties {
  double diameter = 0;  ///< nominal diameter (m)
  double density = 0;   ///< material density (kg/m^3)
  double polydispersity = 0;  ///< diameters uniform in [1 - p, 1 + p] x nominal
  double nominal_mass() const;  ///< rho pi d^3 / 6 (kg)
};

}  // namespace granrt::dem
