#pragma once
// Frozen base state for linear-growth measurements with the nonlinear solver.
//
// A stability analysis linearises about a base profile c_b(z) frozen at one time t*, but in the
// continuum c_b itself evolves (segregation and diffusion keep changing it). To measure the
// nonlinear solver's growth rate about that very profile, the transport tendency of the base is
// subtracted:
//
//   dc/dt = F(c) - F(c_b),    F = E + I  (explicit advection + segregation, implicit diffusion;
//                                         transport/imex_integrator.hpp, transport/transport_operator.hpp)
//
// F(c_b) is evaluated once, with the problem's own velocity callback (for an x-uniform c_b the
// Stokes flow is zero: the buoyancy is balanced by the pressure), coefficients and operators, and
// added as the constant source s = -F(c_b). Then c_b is an exact steady state of the scheme (every
// ARK stage of c_b is c_b, since the explicit and implicit weights both sum to the stage times),
// and a perturbation c' = c - c_b evolves under the full nonlinear operator, i.e. under its
// linearisation about c_b while |c'| is small. s sums to zero over the cells (F does), so the
// large-grain volume stays conserved to round-off.
//
// This is a verification device (tests/continuum/test_linear_vs_nonlinear_growth.cpp), not physics:
// the source is a force that holds the base profile against its own evolution.
#include <vector>

#include "granrt/continuum/transport/imex_integrator.hpp"

namespace granrt::continuum {

/// s = -F(c_base) (1/s per cell) for problem `pb` (which must not have a source already); the
/// returned SourceFn adds s. InputError if c_base has the wrong size.
SourceFn frozen_base_source(const TransportProblem& pb, const std::vector<double>& c_base);

}  // namespace granrt::continuum
