// A small steady chute flow (issue 4 verification 6).
//
// 316 small grains (polydisperse 0.95–1.05 d) in a periodic 6 d x 6 d cell, depth 8 d on
// the rough base, slope 25 deg, from the full preparation (base, random placement, settle,
// tilt). Test-only softening, documented: t_c = 1e-3 s (10x the paper's; dt = t_c/50) so
// that 3 s of flow fit in a few seconds of CPU; the overlaps stay below 5% of d (guard).
// Model.md §2 warns that stiffness changes the flow speed: this test checks flow physics,
// not the paper's numbers.
//
// Checks:
//  1. steady: the acceleration of the mean downslope velocity, fitted (least squares) over
//     (2, 3] s, is below a quarter of the acceleration of the first second; and the velocity
//     did grow from the first second. (Two 0.5 s window means fluctuate by ~4% at steady
//     state — measured to 5 s with this seed — so a fixed 5% bound on their difference was
//     a one-sigma criterion; the drift criterion compares like with like.)
//  2. profile: the time-averaged v(z) (0.5 d bins, last second) increases from the base to
//     the surface, with the lowest bin below 15% of the surface speed (rough base, no plug);
//  3. shape: the deficit v_s - v(z) = A (h - z)^alpha fitted (log-log least squares) over depths
//     1 d .. h - 1.5 d, on the (2, 3] s average and on four 0.25 s blocks. For thick piles
//     (H >~ 20 d) mu(I) gives Bagnold, alpha = 3/2 (test_chute_bagnold.cpp checks that); thin
//     piles near H_stop give a nearly linear profile, alpha = 1 (Silbert et al. 2003, Phys.
//     Fluids 15, 1). This pile is thin and documents that regime. Measured (seed 1): alpha =
//     1.076 on the average, blocks 1.114 1.021 1.058 1.122, block mean 1.079 +- 0.024 (standard
//     error; consecutive blocks are correlated, so this is a lower bound of the uncertainty).
//     Tolerance |alpha - 1| <= 0.15 = the measured offset from 1 (0.08) plus 3 standard errors;
//     we also require the standard error below 0.05 and 3/2 - alpha > 6 se, so the check
//     separates the thin-pile regime from Bagnold (measured: 0.42 = 18 se).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dem_test_support.hpp"

using namespace granrt::dem;

TEST(ChuteFlow, ReachesSteadyStateWithMonotoneDepthProfile) {
  granrt::Case c;
  c.set("geometry.W", 6.0);
  c.set("geometry.L", 6.0);
  c.set("geometry.H", 8.0);
  c.set("geometry.theta_deg", 25.0);
  c.set("material.size_ratio", 1.0);     // one species: the cell size follows the small grains
  c.set("material.density_ratio", 1.0);
  c.set("dem.contact_time", 1e-3);       // test-only softening (see above)
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);
  c.set("dem.threads", 1LL);
  DemParameters par = DemParameters::from_case(c);
  par.large_fraction = 0.0;
  Engine e(par);
  e.prepare();
  const double d = test::kD;
  const long long per_sample = static_cast<long long>(std::lround(0.02 / e.dt()));
  std::vector<double> t, v;
  const int nbins = 40, K = 4;  // K blocks of 0.25 s over (2, 3] s for the exponent's standard error
  std::vector<double> sv(nbins, 0.0), sn(nbins, 0.0);
  std::vector<std::vector<double>> bv(K, std::vector<double>(nbins, 0.0)), bn = bv;
  while (e.time() < 3.0 - 1e-9) {
    e.step(per_sample);
    t.push_back(e.time());
    v.push_back(e.mean_downslope_velocity());
    if (e.time() > 2.0 + 1e-9) {
      const Particles& p = e.particles();
      for (std::size_t i = 0; i < p.n_moving; ++i) {
        const int b = static_cast<int>(std::floor(p.z[i] / (0.5 * d)));
        const int k = std::min(K - 1, static_cast<int>((e.time() - 2.0 - 1e-9) / 0.25));
        if (b >= 0 && b < nbins) {
          sv[b] += p.vy[i];
          sn[b] += 1;
          bv[k][b] += p.vy[i];
          bn[k][b] += 1;
        }
      }
    }
  }
  auto window = [&](double a, double b) {
    double s = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] > a && t[k] <= b) {
        s += v[k];
        ++n;
      }
    return s / n;
  };
  const double v1 = window(0.0, 1.0), va = window(2.0, 2.5), vb = window(2.5, 3.0);
  std::printf("[chute] %zu grains: mean v_y over (0,1] s = %.4f, (2,2.5] = %.4f, (2.5,3] = %.4f m/s (change %.1f%%), "
              "max overlap %.2f%% d\n",
              e.n_moving(), v1, va, vb, 100 * (vb / va - 1), 100 * e.counters().max_overlap / d);
  auto slope = [&](double a, double b) {  // least-squares dv/dt over (a, b]
    double st = 0, sv2 = 0, stt = 0, stv = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] > a && t[k] <= b) {
        st += t[k];
        sv2 += v[k];
        stt += t[k] * t[k];
        stv += t[k] * v[k];
        ++n;
      }
    return (n * stv - st * sv2) / (n * stt - st * st);
  };
  const double accel_early = (window(0.5, 1.0) - window(0.0, 0.5)) / 0.5, accel_late = slope(2.0, 3.0);
  std::printf("[chute] acceleration: first second %.4f m/s^2, (2,3] s %.4f m/s^2\n", accel_early, accel_late);
  EXPECT_LT(std::fabs(accel_late), 0.25 * accel_early);
  EXPECT_GT(va, 1.2 * v1);

  // Time-averaged profile; the surface is the highest bin holding at least half the bulk count.
  double bulk = 0;
  for (int b = 2; b < 10; ++b) bulk = std::max(bulk, sn[b]);
  int top = 0;
  for (int b = 0; b < nbins; ++b)
    if (sn[b] >= 0.5 * bulk) top = b;
  std::vector<double> z, vz;
  for (int b = 0; b <= top; ++b) {
    z.push_back((b + 0.5) * 0.5 * d);
    vz.push_back(sn[b] > 0 ? sv[b] / sn[b] : 0.0);
  }
  const double h = z.back(), vs = vz.back();
  for (std::size_t k = 1; k < vz.size(); ++k) EXPECT_GT(vz[k], vz[k - 1]) << "bin " << k;
  EXPECT_LT(vz.front(), 0.15 * vs);
  // Log-log fit of the deficit against the geometric depth h - z, over depths >= 1 d and
  // heights >= 1.5 d, for the full average and for each 0.25 s block (its own surface speed).
  auto fit = [&](const std::vector<double>& s_v, const std::vector<double>& s_n, int& nfit) {
    const double v_top = s_v[top] / s_n[top];
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int b = 0; b <= top; ++b) {
      const double zb = (b + 0.5) * 0.5 * d, depth = h - zb;
      if (depth < 1.0 * d || zb < 1.5 * d || s_n[b] <= 0) continue;
      const double x = std::log(depth), y = std::log(v_top - s_v[b] / s_n[b]);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      ++n;
    }
    nfit = n;
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  int n = 0, nb = 0;
  const double alpha = fit(sv, sn, n);
  double s1 = 0, s2 = 0;
  std::printf("[chute] block exponents:");
  for (int k = 0; k < K; ++k) {
    const double a = fit(bv[k], bn[k], nb);
    s1 += a;
    s2 += a * a;
    std::printf(" %.3f", a);
  }
  const double bm = s1 / K, se = std::sqrt((s2 - K * bm * bm) / (K - 1) / K);
  std::printf("\n[chute] surface h = %.2f d, v_s = %.4f m/s, base bin v = %.4f m/s, deficit exponent alpha = %.3f (%d bins), "
              "block mean %.3f +- %.3f (standard error, %d blocks)\n",
              h / d, vs, vz.front(), alpha, n, bm, se, K);
  // Thin pile near H_stop: a linear profile (alpha = 1), not Bagnold (see the header).
  EXPECT_NEAR(alpha, 1.0, 0.15);
  EXPECT_LT(se, 0.05);                 // the block spread is what the tolerance is built on
  EXPECT_GT(1.5 - alpha, 6.0 * se);    // distinguishable from Bagnold's 3/2
}
