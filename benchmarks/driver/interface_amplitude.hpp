#pragma once
// The amplitude of a sinusoidal interface between a heavy layer (c = 1) on top and a light one
// (c = 0) below, from the column content of heavy fluid: zeta(x) = H - z_i(x) = int_0^H c dz, so
// A = -(cos(kx) projection of int c dz). Transport changes the column content only through
// horizontal fluxes, d/dt int c dz = -w(z_i) for a sharp interface: exactly the kinematic condition
// of linear Rayleigh–Taylor theory, whatever the vertical smear of the step (docs/verification.md).
// (The time series' lateral_rms is a solid-fraction-weighted depth average, not this quantity.)
#include <cmath>

#include "granrt/diagnostics/field.hpp"

namespace granrt::benchmarks {

/// A of the mode cos(k x) of the interface of the field c (k in 1/m, the grid in metres).
inline double interface_amplitude(const diag::Field& c, double k) {
  const diag::Grid& g = c.grid;
  double num = 0, den = 0;
  for (int i = 0; i < g.nx; ++i) {
    double content = 0;
    for (int kz = 0; kz < g.nz; ++kz) content += c.v[g.index(i, kz)] * g.dz();
    const double ck = std::cos(k * g.x(i));
    num += content * ck;
    den += ck * ck;
  }
  return -num / den;
}

}  // namespace granrt::benchmarks
