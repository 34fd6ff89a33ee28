// Finite-volume transport operators (see transport/transport_operator.hpp).
#include "granrt/continuum/transport/transport_operator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granrt/errors.hpp"

namespace granrt::continuum {

const char* to_string(Limiter lim) {
  switch (lim) {
    case Limiter::minmod: return "minmod";
    case Limiter::van_leer: return "van_leer";
    case Limiter::koren: return "koren";
    case Limiter::none: return "none";
  }
  return "?";
}

TransportOperator::TransportOperator(const diag::Grid& g, Limiter limiter) : g_(g), lim_(limiter) {
  if (!(g.nx == 1 || g.nx >= 3) || g.nz < 2)
    throw InputError("continuum transport: grid needs nx = 1 or nx >= 3 and nz >= 2 (nx = " + std::to_string(g.nx) +
                     ", nz = " + std::to_string(g.nz) + ")");
  if (!(g.W > 0.0) || !(g.H > 0.0)) throw InputError("continuum transport: W and H must be positive");
}

void TransportOperator::explicit_rhs(const std::vector<double>& c, const FaceVelocity& uw,
                                     const std::vector<double>& ws, std::vector<double>& dcdt) const {
  const int nx = g_.nx, nz = g_.nz;
  const double idx = 1.0 / g_.dx(), idz = 1.0 / g_.dz();
  dcdt.assign(g_.size(), 0.0);
  auto C = [&](int i, int k) { return c[g_.index(i, std::clamp(k, 0, nz - 1))]; };  // mirror ghosts in z
  // x-faces (periodic). Face i lies between cells i-1 and i.
  if (nx > 1)
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const double u = uw.U(i, k);
        if (u == 0.0) continue;
        const int l = xm(i), ll = xm(l), r = i, rr = xp(i);
        const double cf = u > 0.0 ? C(l, k) + limited_increment(lim_, C(r, k) - C(l, k), C(l, k) - C(ll, k))
                                  : C(r, k) + limited_increment(lim_, C(l, k) - C(r, k), C(r, k) - C(rr, k));
        const double F = u * cf * idx;
        dcdt[g_.index(l, k)] -= F;
        dcdt[g_.index(r, k)] += F;
      }
  // Interior z-faces k = 1..nz-1 between cells k-1 (below) and k (above): advection + segregation.
  for (int k = 1; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const size_t f = i + static_cast<size_t>(nx) * k;
      const double w = uw.w.empty() ? 0.0 : uw.w[f], s = ws[f];
      if (w == 0.0 && s == 0.0) continue;
      const double cb = C(i, k - 1), ca = C(i, k);
      const double cm = cb + limited_increment(lim_, ca - cb, cb - C(i, k - 2));  // from below
      const double cp = ca + limited_increment(lim_, cb - ca, ca - C(i, k + 1));  // from above
      const double F = (w * (w > 0.0 ? cm : cp) + segregation_flux(s, cm, cp)) * idz;
      dcdt[g_.index(i, k - 1)] -= F;
      dcdt[g_.index(i, k)] += F;
    }
}

void TransportOperator::diffusion_rhs(const std::vector<double>& c, const std::vector<double>& Dx,
                                      const std::vector<double>& Dz, std::vector<double>& dcdt) const {
  const int nx = g_.nx, nz = g_.nz;
  const double idx2 = 1.0 / (g_.dx() * g_.dx()), idz2 = 1.0 / (g_.dz() * g_.dz());
  dcdt.assign(g_.size(), 0.0);
  if (nx > 1)
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const size_t l = g_.index(xm(i), k), r = g_.index(i, k);
        const double F = Dx[r] * (c[r] - c[l]) * idx2;  // minus the flux toward +x, per dx
        dcdt[l] += F;
        dcdt[r] -= F;
      }
  for (int k = 1; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const size_t b = g_.index(i, k - 1), a = g_.index(i, k);
      const double F = Dz[i + static_cast<size_t>(nx) * k] * (c[a] - c[b]) * idz2;
      dcdt[b] += F;
      dcdt[a] -= F;
    }
}

double TransportOperator::explicit_stable_dt(const FaceVelocity& uw, const std::vector<double>& ws, double cfl,
                                             const std::vector<double>& weight, int first_column,
                                             int columns) const {
  const int nx = g_.nx, nz = g_.nz;
  const int i_end = columns < 0 ? nx : first_column + columns;
  const double idx = 1.0 / g_.dx(), idz = 1.0 / g_.dz();
  double rate = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int i = first_column; i < i_end; ++i) {
      const size_t fb = i + static_cast<size_t>(nx) * k, ft = fb + nx;
      double r = 0.0;
      if (nx > 1 && !uw.u.empty()) r += std::max(std::fabs(uw.U(i, k)), std::fabs(uw.U(xp(i), k))) * idx;
      if (!uw.w.empty()) r += std::max(std::fabs(uw.w[fb]), std::fabs(uw.w[ft])) * idz;
      const double sb = k == 0 ? 0.0 : std::fabs(ws[fb]), st = k == nz - 1 ? 0.0 : std::fabs(ws[ft]);
      r += std::max(sb, st) * idz;
      if (!weight.empty()) r *= weight[g_.index(i, k)];
      rate = std::max(rate, r);
    }
  return rate > 0.0 ? cfl / rate : std::numeric_limits<double>::infinity();
}

double TransportOperator::large_volume(const std::vector<double>& c) const {
  double s = 0.0;
  for (double x : c) s += x;
  return s * g_.dx() * g_.dz();
}

}  // namespace granrt::continuum
