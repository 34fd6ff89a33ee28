// Velocity Verlet half-kicks and drift (see integrator.hpp). Units: s, m, m/s, rad/s.
#include "granrt/dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granrt::dem {

namespace {
int thread_count(int threads) {
#ifdef _OPENMP
  return threads > 0 ? threads : omp_get_max_threads();
#else
  (void)threads;
  return 1;
#endif
}
}  // namespace

DriftResult VelocityVerlet::kick_drift_range(Particles& p, double dt, std::size_t begin, std::size_t end,
                                             bool close_first) {
  const double h = 0.5 * dt;
  double *X = p.x.data(), *Y = p.y.data(), *Z = p.z.data();
  double *VX = p.vx.data(), *VY = p.vy.data(), *VZ = p.vz.data();
  double *WX = p.wx.data(), *WY = p.wy.data(), *WZ = p.wz.data();
  const double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  const double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  const double *IM = p.inv_mass.data(), *II = p.inv_inertia.data();
  const double *X0 = p.x0.data(), *Y0 = p.y0.data(), *Z0 = p.z0.data();
  double dmax = 0, zmin = 1e300, zmax = -1e300;
  int bad = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double a = h * IM[i], b = h * II[i];
    if (close_first) {
      VX[i] += a * FX[i];
      VY[i] += a * FY[i];
      VZ[i] += a * FZ[i];
      WX[i] += b * TX[i];
      WY[i] += b * TY[i];
      WZ[i] += b * TZ[i];
    }
    const double vx = VX[i] + a * FX[i], vy = VY[i] + a * FY[i], vz = VZ[i] + a * FZ[i];
    VX[i] = vx;
    VY[i] = vy;
    VZ[i] = vz;
    WX[i] += b * TX[i];
    WY[i] += b * TY[i];
    WZ[i] += b * TZ[i];
    const double x = X[i] + dt * vx, y = Y[i] + dt * vy, z = Z[i] + dt * vz;
    X[i] = x;
    Y[i] = y;
    Z[i] = z;
    const double ex = x - X0[i], ey = y - Y0[i], ez = z - Z0[i];
    const double d2 = ex * ex + ey * ey + ez * ez;
    // d2 is NaN if anything upstream is: the comparison fails and flags it.
    bad |= !(d2 < 1e300) | !std::isfinite(vx + vy + vz + WX[i] + WY[i] + WZ[i]);
    dmax = std::max(dmax, d2);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  return {dmax, bad == 0, zmin, zmax};
}

DriftResult VelocityVerlet::combine(const DriftResult& a, const DriftResult& b) {
  return {std::max(a.max_displacement2, b.max_displacement2), a.finite && b.finite, std::min(a.min_z, b.min_z),
          std::max(a.max_z, b.max_z)};
}

void VelocityVerlet::kick(Particles& p, double dt, int threads) {
  const std::int64_t nm = static_cast<std::int64_t>(p.n_moving);
  const double h = 0.5 * dt;
  double *VX = p.vx.data(), *VY = p.vy.data(), *VZ = p.vz.data();
  double *WX = p.wx.data(), *WY = p.wy.data(), *WZ = p.wz.data();
  const double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  const double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  const double *IM = p.inv_mass.data(), *II = p.inv_inertia.data();
#pragma omp parallel for schedule(static) num_threads(thread_count(threads))
  for (std::int64_t i = 0; i < nm; ++i) {
    double v[3] = {VX[i], VY[i], VZ[i]}, w[3] = {WX[i], WY[i], WZ[i]};
    const double f[3] = {FX[i], FY[i], FZ[i]}, t[3] = {TX[i], TY[i], TZ[i]};
    kick_one(v, w, f, t, IM[i], II[i], h);
    VX[i] = v[0];
    VY[i] = v[1];
    VZ[i] = v[2];
    WX[i] = w[0];
    WY[i] = w[1];
    WZ[i] = w[2];
  }
}

}  // namespace granrt::dem
