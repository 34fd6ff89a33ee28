// A small steady chute flow (docs/dem-chute.md), judged on an ensemble of seeds.
//
// 316 small grains (polydisperse 0.95–1.05 d) in a periodic 6 d x 6 d cell, depth 8 d on
// the rough base, slope 26 deg, from the full preparation (base, random placement, settle,
// tilt), for kSeeds independent seeds (initial.seed = 1..kSeeds, single thread each).
// Test-only softening, documented: t_c = 1e-3 s (10x the paper's; dt = t_c/50) so that 8 s of
// flow per seed fit in a few seconds of CPU; overlap guard raised to 10% d for the same reason
// (a 10x softer contact overlaps ~10x more in the same impact: one seed's collapse just after
// the tilt reached 5.01% d; the steady flows stay below 4.2% d).
// Model.md §2 warns that stiffness changes the flow speed: this test checks flow physics,
// not the paper's numbers.
//
// Why an ensemble. A 316-grain flow is one chaotic realisation whose speed wanders by +-10% over
// seconds (at 25 deg the 0.5 s window means of one seed went 0.29 -> 0.40 m/s at "steady"
// state); any change of the floating-point order (particle sort, skin) gives another
// realisation. A criterion on one realisation is a coin whose bias depends on where the wander
// happens to be. The estimators below are ensemble means over independent seeds, with standard
// errors from the seed-to-seed spread (independent samples, unlike consecutive time blocks).
//
// Set-up choices, measured (2026-12-12):
//  - Slope 26 deg, not 25 as before: at 25 deg the pile sits between H_stop and H_start, and one
//    realisation in six of another particle order (seed 4) never started after the tilt (mean
//    speed < 0.007 m/s throughout: the settled packing held). At 26 deg all 12 realisations (two
//    particle orders x 6 seeds) flow, at 0.46-0.56 m/s over (4, 8] s.
//  - Window (4, 8] s: at 25 deg the ensemble (8 seeds to 8 s) of the 0.5 s window means was
//      0.076 0.165 0.230 0.280 0.316 0.337 0.356 0.352 0.349 0.359 0.358 0.357 0.366 0.364 0.366 0.365 m/s
//    i.e. still accelerating at 2-3 s (ensemble slope 0.040 m/s^2, 20% of the first second's: the
//    single-seed (2, 3] s window used before was not steady) and flat from ~4 s (slope over
//    (4, 8] s 0.004 m/s^2, per-seed sd 0.010).
//
// Checks (ensemble of kSeeds; "mean" = ensemble mean):
//  1. steady: the mean of the per-seed least-squares accelerations over (4, 8] s is below 10% of
//     the mean first-second acceleration (~0.3 m/s^2; the bound is then >5 standard errors of the
//     kSeeds-mean at the measured spread, and the 25 deg ensemble's 2-3 s state, 0.04 of 0.18,
//     would fail it); and every seed's mean velocity over (4, 8] s exceeds 1.2x that of its first
//     second (each pile did start: a jammed seed is a failure, not noise).
//  2. profile: the ensemble- and time-averaged v(z) (0.5 d bins, (4, 8] s) increases from the base
//     to the surface, with the lowest bin below 15% of the surface speed (rough base, no plug);
//  3. shape: the deficit v_s - v(z) = A (h - z)^alpha fitted (log-log least squares) over depths
//     1 d .. h - 1.5 d of the pooled profile. For thick piles (H >~ 20 d) mu(I) gives Bagnold,
//     alpha = 3/2 (test_chute_bagnold.cpp checks that); thin piles near H_stop give a nearly
//     linear profile, alpha = 1 (Silbert et al. 2003, Phys. Fluids 15, 1). This pile is thin and
//     documents that regime. The uncertainty se is the standard error of the kSeeds per-seed
//     exponents. |alpha - 1| <= 0.15 ("nearly linear"), se < 0.05 (the check can resolve the
//     regimes), and 3/2 - alpha > 6 se (distinguishable from Bagnold). Measured: pooled 1.092 and
//     1.087 for the two particle orders, per-seed means 1.089 +- 0.004 and 1.090 +- 0.004 (at
//     25 deg: 1.066 +- 0.010): linear to within ~0.1, and >100 se from 3/2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "chute_profile_support.hpp"
#include "dem_test_support.hpp"

using namespace granrt::dem;
using namespace granrt::dem::test;

namespace {

constexpr int kSeeds = 6;
constexpr double kSpinUp = 4.0, kEnd = 8.0;  // s: averaging window (kSpinUp, kEnd]
constexpr int kBins = 40;                    // 0.5 d bins up to 20 d

struct ThinChuteRun {
  std::vector<double> t, v;  // mean downslope velocity every 0.02 s
  ChuteProfile profile{0.5 * kD, kBins};
  double max_overlap_d = 0;  // over the averaging window
};

ThinChuteRun run_thin_chute(long long seed) {
  granrt::Case c;
  c.set("geometry.W", 6.0);
  c.set("geometry.L", 6.0);
  c.set("geometry.H", 8.0);
  c.set("geometry.theta_deg", 26.0);
  c.set("material.size_ratio", 1.0);     // one species: the cell size follows the small grains
  c.set("material.density_ratio", 1.0);
  c.set("dem.contact_time", 1e-3);       // test-only softening (see above)
  c.set("dem.max_overlap", 0.10);
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);
  c.set("dem.threads", 1LL);
  c.set("initial.seed", seed);
  DemParameters par = DemParameters::from_case(c);
  par.large_fraction = 0.0;
  Engine e(par);
  e.prepare();
  const long long per_sample = std::lround(0.02 / e.dt());
  ThinChuteRun r;
  while (e.time() < kEnd - 1e-9) {
    e.step(per_sample);
    r.t.push_back(e.time());
    r.v.push_back(e.mean_downslope_velocity());
    if (e.time() > kSpinUp + 1e-9) {
      r.profile.add(e);
      r.max_overlap_d = std::max(r.max_overlap_d, e.counters().max_overlap / kD);
    }
  }
  return r;
}

/// Surface bin: the highest holding at least half the bulk count.
int surface_bin(const ChuteProfile& p) {
  double bulk = 0;
  for (int b = 2; b < 10; ++b) bulk = std::max(bulk, p.count[b]);
  int top = 0;
  for (int b = 0; b < kBins; ++b)
    if (p.count[b] >= 0.5 * bulk) top = b;
  return top;
}

/// Log-log fit of the deficit v(top) - v(z) against the geometric depth h - z, over depths >= 1 d
/// and heights >= 1.5 d.
double deficit_exponent(const ChuteProfile& p) {
  const int top = surface_bin(p);
  const double h = p.z(top), v_top = p.v(top);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int b = 0; b <= top; ++b) {
    const double zb = p.z(b), depth = h - zb;
    if (depth < 1.0 * kD || zb < 1.5 * kD || p.count[b] <= 0) continue;
    const double x = std::log(depth), y = std::log(v_top - p.v(b));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct MeanSe {
  double mean = 0, se = 0;
};
MeanSe mean_se(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double s1 = 0, s2 = 0;
  for (double a : x) s1 += a;
  const double m = s1 / n;
  for (double a : x) s2 += (a - m) * (a - m);
  return {m, std::sqrt(s2 / (n - 1) / n)};
}

}  // namespace

TEST(ChuteFlow, EnsembleReachesSteadyStateWithLinearThinPileProfile) {
  std::vector<double> early, late, v_first, v_steady, alpha;
  ChuteProfile pooled(0.5 * kD, kBins);
  for (long long seed = 1; seed <= kSeeds; ++seed) {
    const ThinChuteRun r = run_thin_chute(seed);
    early.push_back((window_mean(r.t, r.v, 0.5, 1.0) - window_mean(r.t, r.v, 0.0, 0.5)) / 0.5);
    late.push_back(ls_slope(r.t, r.v, kSpinUp, kEnd));
    v_first.push_back(window_mean(r.t, r.v, 0.0, 1.0));
    v_steady.push_back(window_mean(r.t, r.v, kSpinUp, kEnd));
    alpha.push_back(deficit_exponent(r.profile));
    pooled.merge(r.profile);
    EXPECT_GT(v_steady.back(), 1.2 * v_first.back()) << "seed " << seed << " did not flow";
    std::printf("[chute] seed %lld: mean v_y (0,1] s %.4f, (4,8] s %.4f m/s; acceleration first second %.4f, (4,8] s %.4f "
                "m/s^2; deficit exponent %.3f; max overlap %.2f%% d\n",
                seed, v_first.back(), v_steady.back(), early.back(), late.back(), alpha.back(), 100 * r.max_overlap_d);
  }
  const MeanSe a_early = mean_se(early), a_late = mean_se(late), v1 = mean_se(v_first), vs = mean_se(v_steady),
               ex = mean_se(alpha);
  std::printf("[chute] ensemble of %d: acceleration first second %.4f +- %.4f, (4,8] s %.4f +- %.4f m/s^2 (standard errors); "
              "v (0,1] %.4f, (4,8] %.4f +- %.4f m/s\n",
              kSeeds, a_early.mean, a_early.se, a_late.mean, a_late.se, v1.mean, vs.mean, vs.se);
  // 1. steady (and, above, every seed did start).
  EXPECT_LT(std::fabs(a_late.mean), 0.1 * a_early.mean);

  // 2. Pooled profile: monotone, no plug at the base.
  const int top = surface_bin(pooled);
  for (int b = 1; b <= top; ++b) EXPECT_GT(pooled.v(b), pooled.v(b - 1)) << "bin " << b;
  EXPECT_LT(pooled.v(0), 0.15 * pooled.v(top));

  // 3. Thin pile near H_stop: a linear profile (alpha = 1), not Bagnold (see the header).
  const double a = deficit_exponent(pooled);
  std::printf("[chute] pooled profile: surface h = %.2f d, v_s = %.4f m/s, base bin v = %.4f m/s; deficit exponent %.3f, "
              "per-seed mean %.3f +- %.3f (standard error)\n",
              pooled.z(top) / kD, pooled.v(top), pooled.v(0), a, ex.mean, ex.se);
  EXPECT_NEAR(a, 1.0, 0.15);
  EXPECT_LT(ex.se, 0.05);            // the seed spread is what the tolerance is built on
  EXPECT_GT(1.5 - a, 6.0 * ex.se);   // distinguishable from Bagnold's 3/2
}
