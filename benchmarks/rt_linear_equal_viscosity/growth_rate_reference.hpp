#pragma once
// The analytic reference of the linear Rayleigh–Taylor benchmark: the growth rate of the case's
// interface mode from the layered-Stokes dispersion relation (rt_analytic.hpp, the 8x8 two-layer
// system), for the two layers, densities, viscosity, gravity normal to the layers, walls and
// wavelength the case declares.
#include "granrt/case.hpp"

namespace granrt::benchmarks {

/// sigma (1/s) of the interface perturbation of a two-layer case with constant viscosity and the
/// linear density law (continuum.model.*): heavy (c = 1) layer on top of the light (c = 0) one.
double rt_linear_growth_rate(const Case& c);

}  // namespace granrt::benchmarks
