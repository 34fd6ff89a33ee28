#pragma once
// The continuum's name for the bidisperse mixture (granrt/mixture.hpp, the one model of the two
// species shared with the DEM, the calibration and the diagnostics).
#include "granrt/mixture.hpp"

namespace granrt::continuum {

using Material = ::granrt::Mixture;

}  // namespace granrt::continuum
