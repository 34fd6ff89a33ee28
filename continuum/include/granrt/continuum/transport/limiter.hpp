#pragma once
// Slope limiters for the MUSCL reconstruction of face values.
//
// Face value reconstructed from cell j towards the face between j and b
// (a = the cell behind j, b = the cell ahead of j in that direction):
//   c_face = c_j + (1/2) psi(r) (c_j - c_a),   r = (c_b - c_j) / (c_j - c_a)
// written division-safe as c_j + increment(num = c_b - c_j, den = c_j - c_a).
// Every limiter here satisfies 0 <= psi(r) <= min(2 r, 2) (Sweby's TVD region), so
// c_face lies between c_j and c_b: face values never leave the range of the two
// neighbouring cells, and a local extremum (num den <= 0) gets zero slope.
//   minmod : psi = max(0, min(1, r))                       most diffusive
//   van_leer: psi = (r + |r|) / (1 + |r|)                  smooth
//   koren  : psi = max(0, min(2 r, (1 + 2 r)/3, 2))         third-order (kappa = 1/3) on smooth
//            monotone data, TVD
//   none   : psi = 1, unlimited second-order upwind (kappa = -1). NOT bounded; for
//            verification only: its RHS is smooth in c, so it exposes the temporal order
//            of the integrator that the limiters' switching (Lipschitz, not C^1) blurs.
#include <algorithm>
#include <cmath>

namespace granrt::continuum {

enum class Limiter { minmod, van_leer, koren, none };

/// (1/2) psi(r) den with r = num / den, without dividing (safe for den -> 0).
inline double limited_increment(Limiter lim, double num, double den) {
  if (lim == Limiter::none) return 0.5 * den;
  if (num * den <= 0.0) return 0.0;  // extremum or flat: first order, keeps bounds
  const double a = std::fabs(num), b = std::fabs(den), s = den > 0.0 ? 1.0 : -1.0;
  switch (lim) {
    case Limiter::minmod: return 0.5 * s * std::min(a, b);
    case Limiter::van_leer: return s * a * b / (a + b);  // (1/2) 2 a b / (a + b)
    case Limiter::koren: return 0.5 * s * std::min({2.0 * a, (b + 2.0 * a) / 3.0, 2.0 * b});
    case Limiter::none: break;
  }
  return 0.0;
}

const char* to_string(Limiter lim);

}  // namespace granrt::continuum
