// The scaled Hertz-Tsuji collision and LAMMPS's e -> eta polynomial (see tsuji_damping.hpp).
#include "granrt/dem/tsuji_damping.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::dem {

TsujiCollision tsuji_collision(double eta) {
  // x'' = -x^{3/2} - eta x^{1/4} x'. The damping term is not smooth at x = 0 (x^{1/4}), which
  // makes RK4 first order there: steps of 1e-5 while x < 1e-2 (start and end of the contact),
  // 1e-3 elsewhere, give e to ~1e-8 (checked against steps 10x finer).
  auto accel = [eta](double x, double u) {
    if (!(x > 0)) return 0.0;
    const double s = std::sqrt(x);
    return -(x * s) - eta * std::sqrt(s) * u;
  };
  TsujiCollision c;
  double x = 0, u = 1, t = 0;
  while (t < 1e3) {  // an overdamped contact creeps back to x = 0 without crossing: no rebound
    const double h = x > 1e-2 ? 1e-3 : 1e-5;
    const double k1x = u, k1u = accel(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double un = u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
    if (t > 0 && xn < 0) {  // the surfaces part within this step: interpolate the crossing
      const double f = x / (x - xn);
      c.restitution = -(u + f * (un - u));
      c.duration = t + f * h;
      return c;
    }
    x = xn;
    u = un;
    t += h;
    if (x > c.max_overlap) c.max_overlap = x;
  }
  c.restitution = 0;
  c.duration = std::numeric_limits<double>::infinity();
  return c;
}

double tsuji_eta(double restitution) {
  constexpr double kEtaMax = 2.0;  // e(2) = 0.0019; more damped contacts creep back over ever longer times
  const double e_min = tsuji_collision(kEtaMax).restitution;
  if (!(restitution > e_min && restitution <= 1.0)) {
    std::ostringstream m;
    m << "key 'material.restitution' = " << restitution << ": the hertz contact (Tsuji damping) reaches restitutions in ("
      << e_min << ", 1] only";
    throw InputError(m.str());
  }
  if (restitution == 1.0) return 0.0;
  double lo = 0.0, hi = kEtaMax;  // e(lo) > restitution >= e(hi); e decreases with eta
  while (hi - lo > 1e-13 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (tsuji_collision(mid).restitution > restitution) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double lammps_tsuji_eta(double e) {
  // pair_granular.cpp: 1.2728-4.2783*cor+11.087*square(cor)-22.348*cube(cor)+27.467*powint(cor,4)
  // -18.022*powint(cor,5)+4.8218*powint(cor,6) (math_special: square = x*x, cube = x*x*x,
  // powint by repeated squaring).
  const double e2 = e * e, e4 = e2 * e2;
  return 1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * (e * e * e) + 27.467 * e4 - 18.022 * (e * e4) +
         4.8218 * (e2 * e4);
}

double lammps_tsuji_input(double eta) {
  if (!(eta >= lammps_tsuji_eta(1.0))) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = 1.0;  // eta(lo) >= eta > eta(hi)
  if (eta >= lammps_tsuji_eta(0.0)) return 0.0;
  for (int k = 0; k < 200 && std::nextafter(lo, 2.0) < hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (lammps_tsuji_eta(mid) >= eta) lo = mid;
    else hi = mid;
  }
  return std::fabs(lammps_tsuji_eta(lo) - eta) <= std::fabs(lammps_tsuji_eta(hi) - eta) ? lo : hi;
}

}  // namespace granrt::dem
