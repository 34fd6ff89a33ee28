// Species properties: nominal mass m = rho pi d^3 / 6 (kg).
#include "granrt/dem/species.hpp"

#include <numbers>

namespace granrt::dem {

double SpeciesProperties::nominal_mass() const {
  return density * std::numbers::pi * diameter * diameter * diameter / 6.0;
}

}  // namespace granrt::dem
