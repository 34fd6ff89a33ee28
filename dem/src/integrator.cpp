// Velocity Verlet half-kicks and drift (see integrator.hpp). Units: s, m, m/s, rad/s.
#include "granrt/dem/integrator.hpp"
#include "granrt/dem/thread_count.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "avx512.hpp"

#include "granrt/dem/contact_forces.hpp"

namespace granrt::dem {

namespace {
// The particle arrays the integrator reads and writes (one place for the three loops).
struct StateView {
  double *X, *Y, *Z, *VX, *VY, *VZ, *WX, *WY, *WZ;
  const double *FX, *FY, *FZ, *TX, *TY, *TZ, *IM, *II, *X0, *Y0, *Z0;
  explicit StateView(Particles& p)
      : X(p.x.data()), Y(p.y.data()), Z(p.z.data()), VX(p.vx.data()), VY(p.vy.data()), VZ(p.vz.data()),
        WX(p.wx.data()), WY(p.wy.data()), WZ(p.wz.data()), FX(p.fx.data()), FY(p.fy.data()), FZ(p.fz.data()),
        TX(p.tx.data()), TY(p.ty.data()), TZ(p.tz.data()), IM(p.inv_mass.data()), II(p.inv_inertia.data()),
        X0(p.x0.data()), Y0(p.y0.data()), Z0(p.z0.data()) {}
};

#if GRANRT_DEM_AVX512
// kick_drift_range eight particles at a time: the same element-wise operations in the
// same order (no FMA contraction in this library), so bit-identical. The reductions are
// exact whatever the order: max and min ignore NaN as std::max(acc, x) and
// std::min(acc, x) do (a NaN is flagged through `finite`).
__attribute__((target("avx512f,avx512vl,avx512dq"))) DriftResult kick_drift_avx512(Particles& p, double dt,
                                                                                      std::size_t begin,
                                                                                      std::size_t end,
                                                                                      bool close_first) {
  const double h = 0.5 * dt;
  const StateView st(p);
  const __m512d vh = _mm512_set1_pd(h), vdt = _mm512_set1_pd(dt), big = _mm512_set1_pd(1e300);
  __m512d dmax = _mm512_setzero_pd(), zmin = _mm512_set1_pd(1e300), zmax = _mm512_set1_pd(-1e300);
  __mmask8 bad = 0;
  for (std::size_t i = begin; i < end; i += 8) {
    const std::size_t left = end - i;
    const __mmask8 m = left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
#define LD(A) _mm512_maskz_loadu_pd(m, A + i)
    const __m512d a = _mm512_mul_pd(vh, LD(st.IM)), b = _mm512_mul_pd(vh, LD(st.II));
    const __m512d fx = LD(st.FX), fy = LD(st.FY), fz = LD(st.FZ), tx = LD(st.TX), ty = LD(st.TY), tz = LD(st.TZ);
    __m512d vx = LD(st.VX), vy = LD(st.VY), vz = LD(st.VZ), wx = LD(st.WX), wy = LD(st.WY), wz = LD(st.WZ);
    if (close_first) {
      vx = _mm512_add_pd(vx, _mm512_mul_pd(a, fx));
      vy = _mm512_add_pd(vy, _mm512_mul_pd(a, fy));
      vz = _mm512_add_pd(vz, _mm512_mul_pd(a, fz));
      wx = _mm512_add_pd(wx, _mm512_mul_pd(b, tx));
      wy = _mm512_add_pd(wy, _mm512_mul_pd(b, ty));
      wz = _mm512_add_pd(wz, _mm512_mul_pd(b, tz));
    }
    vx = _mm512_add_pd(vx, _mm512_mul_pd(a, fx));
    vy = _mm512_add_pd(vy, _mm512_mul_pd(a, fy));
    vz = _mm512_add_pd(vz, _mm512_mul_pd(a, fz));
    wx = _mm512_add_pd(wx, _mm512_mul_pd(b, tx));
    wy = _mm512_add_pd(wy, _mm512_mul_pd(b, ty));
    wz = _mm512_add_pd(wz, _mm512_mul_pd(b, tz));
    _mm512_mask_storeu_pd(st.VX + i, m, vx);
    _mm512_mask_storeu_pd(st.VY + i, m, vy);
    _mm512_mask_storeu_pd(st.VZ + i, m, vz);
    _mm512_mask_storeu_pd(st.WX + i, m, wx);
    _mm512_mask_storeu_pd(st.WY + i, m, wy);
    _mm512_mask_storeu_pd(st.WZ + i, m, wz);
    const __m512d x = _mm512_add_pd(LD(st.X), _mm512_mul_pd(vdt, vx));
    const __m512d y = _mm512_add_pd(LD(st.Y), _mm512_mul_pd(vdt, vy));
    const __m512d z = _mm512_add_pd(LD(st.Z), _mm512_mul_pd(vdt, vz));
    _mm512_mask_storeu_pd(st.X + i, m, x);
    _mm512_mask_storeu_pd(st.Y + i, m, y);
    _mm512_mask_storeu_pd(st.Z + i, m, z);
    const __m512d ex = _mm512_sub_pd(x, LD(st.X0)), ey = _mm512_sub_pd(y, LD(st.Y0)), ez = _mm512_sub_pd(z, LD(st.Z0));
#undef LD
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey)), _mm512_mul_pd(ez, ez));
    const __m512d s = _mm512_add_pd(
        _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(_mm512_add_pd(vx, vy), vz), wx), wy), wz);
    // !(d2 < 1e300) | !isfinite(s)  (fpclass 0x99: NaN or infinity)
    bad |= static_cast<__mmask8>((_mm512_cmp_pd_mask(d2, big, _CMP_NLT_UQ) | _mm512_fpclass_pd_mask(s, 0x99)) & m);
    // std::max(dmax, d2) = dmax < d2 ? d2 : dmax; std::min(zmin, z) = z < zmin ? z : zmin
    dmax = _mm512_mask_mov_pd(dmax, _mm512_mask_cmp_pd_mask(m, dmax, d2, _CMP_LT_OQ), d2);
    zmin = _mm512_mask_mov_pd(zmin, _mm512_mask_cmp_pd_mask(m, z, zmin, _CMP_LT_OQ), z);
    zmax = _mm512_mask_mov_pd(zmax, _mm512_mask_cmp_pd_mask(m, zmax, z, _CMP_LT_OQ), z);
  }
  alignas(64) double dm[8], zn[8], zx[8];
  _mm512_store_pd(dm, dmax);
  _mm512_store_pd(zn, zmin);
  _mm512_store_pd(zx, zmax);
  double d = 0, lo = 1e300, hi = -1e300;
  for (int l = 0; l < 8; ++l) {
    d = std::max(d, dm[l]);
    lo = std::min(lo, zn[l]);
    hi = std::max(hi, zx[l]);
  }
  return {d, bad == 0, lo, hi};
}
#endif
}  // namespace

DriftResult VelocityVerlet::kick_drift_range(Particles& p, double dt, std::size_t begin, std::size_t end,
                                             bool close_first) {
#if GRANRT_DEM_AVX512
  if (ContactForces::vector_kernel()) return kick_drift_avx512(p, dt, begin, end, close_first);
#endif
  const double h = 0.5 * dt;
  const StateView st(p);
  double dmax = 0, zmin = 1e300, zmax = -1e300;
  int bad = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double a = h * st.IM[i], b = h * st.II[i];
    if (close_first) {
      st.VX[i] += a * st.FX[i];
      st.VY[i] += a * st.FY[i];
      st.VZ[i] += a * st.FZ[i];
      st.WX[i] += b * st.TX[i];
      st.WY[i] += b * st.TY[i];
      st.WZ[i] += b * st.TZ[i];
    }
    const double vx = st.VX[i] + a * st.FX[i], vy = st.VY[i] + a * st.FY[i], vz = st.VZ[i] + a * st.FZ[i];
    st.VX[i] = vx;
    st.VY[i] = vy;
    st.VZ[i] = vz;
    st.WX[i] += b * st.TX[i];
    st.WY[i] += b * st.TY[i];
    st.WZ[i] += b * st.TZ[i];
    const double x = st.X[i] + dt * vx, y = st.Y[i] + dt * vy, z = st.Z[i] + dt * vz;
    st.X[i] = x;
    st.Y[i] = y;
    st.Z[i] = z;
    const double ex = x - st.X0[i], ey = y - st.Y0[i], ez = z - st.Z0[i];
    const double d2 = ex * ex + ey * ey + ez * ez;
    // d2 is NaN if anything upstream is: the comparison fails and flags it.
    bad |= !(d2 < 1e300) | !std::isfinite(vx + vy + vz + st.WX[i] + st.WY[i] + st.WZ[i]);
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
  const StateView st(p);
#pragma omp parallel for schedule(static) num_threads(thread_count(threads))
  for (std::int64_t i = 0; i < nm; ++i) {
    double v[3] = {st.VX[i], st.VY[i], st.VZ[i]}, w[3] = {st.WX[i], st.WY[i], st.WZ[i]};
    const double f[3] = {st.FX[i], st.FY[i], st.FZ[i]}, t[3] = {st.TX[i], st.TY[i], st.TZ[i]};
    kick_one(v, w, f, t, st.IM[i], st.II[i], h);
    st.VX[i] = v[0];
    st.VY[i] = v[1];
    st.VZ[i] = v[2];
    st.WX[i] = w[0];
    st.WY[i] = w[1];
    st.WZ[i] = w[2];
  }
}

}  // namespace granrt::dem
