#pragma once
// Shared set-up for the DEM tests: the paper parameters (model.md §2) from the default
// case, with the base, floor and gravity switched off so that each test builds exactly
// the configuration it needs.
#include <cmath>

#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/parameters.hpp"

namespace granrt::dem::test {

inline constexpr double kD = 6e-3;  // d_small (m)

/// Paper parameters in a W x L box (in d), no base, no floor, single thread by default.
inline DemParameters paper_parameters(double W_d = 20, double L_d = 20) {
  Case c;
  c.set("geometry.W", W_d);
  c.set("geometry.L", L_d);
  c.set("dem.threads", 1LL);
  DemParameters p = DemParameters::from_case(c);
  p.rough_base = false;
  p.floor = false;
  return p;
}

/// Recompute the pair coefficients after changing e, mu, t_c or damping fractions.
inline void recompute_coefficients(DemParameters& p, double kt_over_kn = 2.0 / 7.0, double tangential_damping = 0.0) {
  p.coefficients = PairCoefficients::from_contact_time(p.species, p.contact_time, p.restitution, p.friction, kt_over_kn,
                                                       tangential_damping);
}

inline double nominal_radius(const DemParameters& p, Species s) { return 0.5 * p.species[s].diameter; }

}  // namespace granrt::dem::test
