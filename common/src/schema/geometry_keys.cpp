// [geometry]: box, slope and gravity. Coordinates: y downslope, x across, z normal to the bed.
#include "granrt/case_schema.hpp"

namespace granrt {
void add_geometry_keys(Schema& s) {
  s.choice("geometry.length_unit", "d_small", {"d_small", "m"},
           "Unit of every length key of the case (geometry, initial): small-particle diameters or metres");
  auto& H = s.real("geometry.H", 20.0, "length_unit", "Flow depth H (normal to the bed)", 0.0, 1e6);
  H.min_inclusive = false;
  auto& W = s.real("geometry.W", 80.0, "length_unit", "Width W across the slope (x, periodic)", 0.0, 1e6);
  W.min_inclusive = false;
  auto& L = s.real("geometry.L", 10.0, "length_unit", "Length L along the flow (y, periodic): the DEM box; the length the continuum's 2D state averages over (its initial.noise_kind = \"grains\" seed)", 0.0, 1e6);
  L.min_inclusive = false;
  auto& th = s.real("geometry.theta_deg", 23.0, "deg", "Slope angle theta of the incline", 0.0, 90.0);
  th.max_inclusive = false;
  auto& g = s.real("geometry.gravity", 9.81, "m/s^2", "Magnitude of gravity", 0.0, 1000.0);
  g.min_inclusive = false;
}
}  // namespace granrt
