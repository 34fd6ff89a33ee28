// Validation and text conversion for the staggered grid and wall conditions.
#include "granrt/continuum/stokes/staggered_grid.hpp"

#include <cmath>

#include "granrt/errors.hpp"

namespace granrt::continuum {

WallBc parse_wall_bc(const std::string& text, const std::string& key) {
  if (text == "no_slip") return WallBc::no_slip;
  if (text == "free_slip") return WallBc::free_slip;
  throw InputError(key + " = \"" + text + "\": expected \"no_slip\" or \"free_slip\"");
}

const char* to_string(WallBc bc) { return bc == WallBc::no_slip ? "no_slip" : "free_slip"; }

void StaggeredGrid::validate() const {
  if (nx < 4 || nz < 4)
    throw InputError("Stokes grid " + std::to_string(nx) + " x " + std::to_string(nz) +
                     ": need at least 4 cells in each direction");
  if (!(width > 0.0) || !(height > 0.0) || !std::isfinite(width) || !std::isfinite(height))
    throw InputError("Stokes domain " + std::to_string(width) + " x " + std::to_string(height) +
                     ": width and height must be positive and finite");
}

}  // namespace granrt::continuum
