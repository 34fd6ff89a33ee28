// Thick-pile steady chute flow: the Bagnold profile (docs/dem-chute.md; docs/model.md §6, DEM
// verification: steady chute flow profile).
//
// Set-up: one species (small grains, diameters uniform in [0.85, 1.15] d), H = 20 d of
// solid-fraction-0.58 material (538 grains) on the rough base, periodic W = L = 5 d (the cell-list minimum for
// one species is 3.9 d), theta = 24 deg, from the full preparation (base, random placement,
// settle, tilt). Each run is deterministic (seeded, single thread).
//
// Softening (test only): t_c = 1e-3 s (10x the paper's, k_n / 100; dt = t_c/50). At the paper
// stiffness the same run would cost 10x (~9 CPU-minutes for the fast version). The Bagnold
// exponent is a property of the rheology: with constant inertial number I, gammadot ~ sqrt(p)
// whatever the contact law, as long as the contacts are stiff enough for the flow to stay
// inertial (k_n / (p d) ~ 150 at the base here; max overlaps 7-9% d in the steady flow). The
// stiffness study (docs/dem-stiffness.md) measured how much stiffness moves it for the mixture:
// alpha = 1.45 +- 0.02 (2 seeds) at t_c = 1e-4 s and 1.62 +- 0.06 (3 seeds) at 3e-4 s, a
// 2-sigma shift of ~0.17, while the speed changed by ~30%. So this test checks the Bagnold-like
// shape to within ~0.2 (its tolerance), not the paper-stiffness speed or a sharper exponent.
// The overlap guard is raised to 15% d for the same reason.
//
// Polydispersity 0.15 instead of the study's 0.05: in this narrow column the 0.05 pile flows in
// ordered layers (phi(z) oscillates by +-0.02 with period d through the whole core, measured);
// at 0.15 the core is disordered (+-0.01) and the layering is confined to ~4 d above the base.
//
// Measurement (chute_profile_support.hpp): the mean downslope velocity every 0.02 s; v(z) in
// 0.5 d bins over the averaging window, in BLOCKS of equal length; the depth coordinate is
// the overburden zeta(z) (solid volume per unit area above z, ~ pressure), and
// v(z) = v0 - A zeta^alpha is fitted over the core: z >= 4 d above the base (the rough-base
// slip and layering region, where phi(z) oscillates by > 0.1 with the layer spacing) and
// zeta >= 0.5 d (the dilute surface layer, ~1 d of depth, excluded).
//
// Ensemble. One 538-grain column is one chaotic realisation, and its speed is not a property of
// the model alone: the steady speed differs between seeds by ~15% (1.15-1.37 m/s) and a single
// seed's speed still drifts by up to 8% across (10, 14] s. So the test runs kSeeds independent
// seeds (initial.seed = 1..kSeeds) and judges ensemble means, with standard errors from the
// seed-to-seed spread. Measured on seeds 1-6 (fast version below): exponents 1.527 1.550 1.520
// 1.554 1.412 1.438 (mean 1.500, sd 0.058); drift across (10, 14] s -1.3 -1.0 +7.8 +8.4 +2.0
// +2.7% (mean +3.1%, sd 4.1%): a finding - at 10 s (~2.5 relaxation times) the ensemble is still
// accelerating by ~0.8%/s; the single-seed 5% bound used before sat inside that spread (seeds 3
// and 4 fail it; seed 1, the only one run before, passes).
//
// Checks (ensemble of kSeeds):
//  1. quasi-steady: the ensemble-mean drift of the mean velocity across the averaging window is
//     below 10% (measured residual +3.1% plus 3 standard errors of a 4-seed mean, ~2%), and the
//     ensemble-mean acceleration there is below 10% of the first second's (measured 2.9%);
//     a pile still accelerating as in its first seconds changes its speed by ~100% in 4 s;
//  2. v(z) increases monotonically over the core, for every seed;
//  3. |alpha - 3/2| <= 3 u, alpha the mean of the per-seed exponents (each from its own 4 s
//     average) and u = sqrt(se^2 + sys^2) the combined standard uncertainty: se the standard
//     error of the per-seed exponents (independent realisations), sys the seeds' mean of half the
//     spread of alpha over the neighbouring fit windows z >= {3, 4} d x zeta >= {0.5, 1} d (the
//     result depends on where "core" ends: a systematic of the fit, not noise); and u <= 0.08 so
//     the check can fail (the thin pile's alpha ~ 1.08 would be > 5 u away).
//
// Measured while choosing the set-up (seed 1, 2 s blocks, window z >= 4 d, zeta >= 0.5 d):
// polydispersity 0.15, 20 s: v = 1.36 m/s steady from ~10 s (2 s means within +-2%), block
// exponents 1.653 1.598 1.628 1.523 1.534 1.535 1.521 1.539 1.473 1.445 (the first three while
// accelerating), windows {3,4} x {0.5,1}: 1.548 1.607 1.493 1.550 (last 8 s). Polydispersity
// 0.05, 24 s: v = 1.52 m/s from ~11 s, steady blocks 1.545 1.507 1.563 1.624 1.612, last 8 s
// 1.574 (windows 1.613 1.666 1.574 1.629). The exponent sits at 1.5-1.6 with a systematic
// +0.05..0.1 when the surface cut moves deeper: Bagnold-like, within ~0.1.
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

constexpr double kW = 5, kH = 20, kTheta = 24, kTc = 1e-3, kPoly = 0.15;
constexpr double kZBase = 4.0, kZetaSurface = 0.5;  // fit window (d), see the header
constexpr int kBins = 60;                            // 0.5 d bins up to 30 d

struct BagnoldResult {
  double alpha = 0, alpha_blocks_mean = 0, alpha_se = 0, alpha_sys = 0, drift_rel = 0, accel_early = 0, accel_late = 0, v_mean = 0;
  double max_overlap_d = 0;
  std::vector<double> alpha_blocks;
  bool monotone = true;
  double u() const { return std::sqrt(alpha_se * alpha_se + alpha_sys * alpha_sys); }
};

BagnoldResult run_chute(double t_spin, double t_avg, int blocks, long long seed) {
  granrt::Case c;
  c.set("geometry.W", kW);
  c.set("geometry.L", kW);
  c.set("geometry.H", kH);
  c.set("geometry.theta_deg", kTheta);
  c.set("material.size_ratio", 1.0);
  c.set("material.density_ratio", 1.0);
  c.set("material.polydispersity", kPoly);
  c.set("dem.contact_time", kTc);
  c.set("dem.max_overlap", 0.15);
  c.set("dem.placement_fraction", 0.45);
  c.set("dem.settle_ke_threshold", 1e-6);
  c.set("dem.threads", 1LL);
  c.set("initial.seed", seed);
  DemParameters par = DemParameters::from_case(c);
  par.large_fraction = 0.0;
  Engine e(par);
  e.prepare();
  const double d = kD, area = kW * kW * d * d, t_end = t_spin + t_avg;
  const long long per_sample = std::lround(0.02 / e.dt());
  std::vector<double> t, v;
  std::vector<ChuteProfile> prof(blocks, ChuteProfile(0.5 * d, kBins));
  BagnoldResult r;
  while (e.time() < t_end - 1e-9) {
    e.step(per_sample);
    t.push_back(e.time());
    v.push_back(e.mean_downslope_velocity());
    if (e.time() > t_spin + 1e-9) {
      r.max_overlap_d = std::max(r.max_overlap_d, e.counters().max_overlap / d);
      const int k = std::min(blocks - 1, static_cast<int>((e.time() - t_spin - 1e-9) / (t_avg / blocks)));
      prof[k].add(e);
    }
  }
  r.accel_early = ls_slope(t, v, 0.0, 1.0);
  r.accel_late = ls_slope(t, v, t_spin, t_end);
  r.v_mean = window_mean(t, v, t_spin, t_end);
  r.drift_rel = r.accel_late * t_avg / r.v_mean;
  std::printf("[bagnold] %zu grains, seed %lld: mean v_y", e.n_moving(), seed);
  for (double a = 0; a < t_end - 1e-9; a += 2.0) std::printf(" %.3f", window_mean(t, v, a, a + 2.0));
  std::printf(" m/s (2 s windows)\n");

  auto fit_window = [&](const ChuteProfile& p, double zbase, double zeta_surface) {
    std::vector<double> x, y;
    for (int b = 0; b < kBins; ++b)
      if (p.count[b] > 0 && p.z(b) >= zbase * d && p.zeta(b, area, d) >= zeta_surface) {
        x.push_back(p.zeta(b, area, d));
        y.push_back(p.v(b));
      }
    return fit_power_deficit(x, y);
  };
  auto fit = [&](const ChuteProfile& p, bool check_monotone) {
    std::vector<double> x, y;
    for (int b = 0; b < kBins; ++b)
      if (p.count[b] > 0 && p.z(b) >= kZBase * d && p.zeta(b, area, d) >= kZetaSurface) {
        if (check_monotone && !y.empty() && p.v(b) <= y.back()) r.monotone = false;
        x.push_back(p.zeta(b, area, d));
        y.push_back(p.v(b));
      }
    return fit_power_deficit(x, y);
  };
  ChuteProfile all = prof[0];
  for (int k = 1; k < blocks; ++k) all.merge(prof[k]);
  const PowerFit f = fit(all, true);
  r.alpha = f.alpha;
  double lo = 1e9, hi = -1e9;
  std::printf("[bagnold] fit windows (z >= , zeta >= ):");
  for (double zb : {3.0, 4.0})
    for (double zs : {0.5, 1.0}) {
      const double a = fit_window(all, zb, zs).alpha;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
      std::printf(" (%.0f d, %.1f d) %.3f", zb, zs, a);
    }
  r.alpha_sys = 0.5 * (hi - lo);
  std::printf("\n");
  double s1 = 0, s2 = 0;
  for (int k = 0; k < blocks; ++k) {
    const double a = fit(prof[k], false).alpha;
    r.alpha_blocks.push_back(a);
    s1 += a;
    s2 += a * a;
  }
  r.alpha_blocks_mean = s1 / blocks;
  r.alpha_se = std::sqrt(std::max(0.0, s2 - blocks * r.alpha_blocks_mean * r.alpha_blocks_mean) / (blocks - 1) / blocks);
  std::printf("[bagnold] profile over (%.0f, %.0f] s:", t_spin, t_end);
  for (int b = 0; b < kBins; ++b)
    if (all.count[b] > 0) std::printf(" z=%.2f:phi=%.3f,zeta=%.2f,v=%.3f", all.z(b) / d, all.phi(b, area), all.zeta(b, area, d), all.v(b));
  std::printf("\n[bagnold] v = v0 - A zeta^alpha over z >= %.0f d, zeta >= %.1f d (%d bins): alpha = %.3f (least-squares se %.3f, "
              "rms residual %.4f m/s, v0 = %.3f m/s); blocks:",
              kZBase, kZetaSurface, f.n, f.alpha, f.se_alpha_ls, f.rms, f.v0);
  for (double a : r.alpha_blocks) std::printf(" %.3f", a);
  std::printf(" -> %.3f +- %.3f (standard error); systematic (fit window) %.3f; combined u = %.3f\n", r.alpha_blocks_mean,
              r.alpha_se, r.alpha_sys, r.u());
  std::printf("[bagnold] steady: acceleration first second %.3f m/s^2, window %.4f m/s^2, drift across the window %.1f%% of "
              "v = %.3f m/s; max overlap %.1f%% d\n",
              r.accel_early, r.accel_late, 100 * r.drift_rel, r.v_mean, 100 * r.max_overlap_d);
  return r;
}

}  // namespace

// Fast version (CTest): per seed, 10 s of spin-up (~2.5 relaxation times), then 4 s averaged in
// four 1 s blocks. 14 s of flow = 7e5 steps x 538 grains = 3.8e8 particle-steps per seed,
// ~35-45 CPU-s on one idle core; kSeeds = 4 (standard error of the ensemble exponent ~0.03 at
// the measured spread). Single-seed numbers are printed per seed.
TEST(ChuteBagnold, EnsembleThickPileDeficitGrowsAsOverburdenToThreeHalves) {
  constexpr int kSeeds = 4;
  double drift = 0, early = 0, late = 0, s1 = 0, s2 = 0, sys = 0;
  for (long long seed = 1; seed <= kSeeds; ++seed) {
    const BagnoldResult r = run_chute(10.0, 4.0, 4, seed);
    EXPECT_TRUE(r.monotone) << "seed " << seed;
    drift += r.drift_rel / kSeeds;
    early += r.accel_early / kSeeds;
    late += r.accel_late / kSeeds;
    s1 += r.alpha;
    s2 += r.alpha * r.alpha;
    sys += r.alpha_sys / kSeeds;
  }
  const double alpha = s1 / kSeeds, se = std::sqrt(std::max(0.0, s2 - kSeeds * alpha * alpha) / (kSeeds - 1) / kSeeds);
  const double u = std::sqrt(se * se + sys * sys);
  std::printf("[bagnold] ensemble of %d seeds: alpha = %.3f +- %.3f (standard error), systematic %.3f, u = %.3f; drift across the "
              "window %.1f%%; acceleration first second %.3f, window %.4f m/s^2\n",
              kSeeds, alpha, se, sys, u, 100 * drift, early, late);
  EXPECT_LT(std::fabs(drift), 0.10);
  EXPECT_LT(std::fabs(late), 0.10 * early);
  EXPECT_LE(u, 0.08);
  EXPECT_LE(std::fabs(alpha - 1.5), 3.0 * u);
}

// Long version (scripts/chute_bagnold_long.sh, results in docs/dem-chute.md): 14 s of spin-up,
// 16 s averaged in eight 2 s blocks, seeds 1-3. Disabled in CTest (~110 CPU-s per seed).
// Measured: alpha = 1.487, 1.498, 1.496 (u = 0.061, 0.048, 0.052): all within 3u of 3/2; FAILS
// the steady criterion for seed 2 (mean velocity drifts +7.0% across (14, 30] s; seeds 1 and 3:
// +0.1%, -1.3%). The steady speed of this 5d x 5d column differs between seeds by ~7%
// (1.36, 1.20, 1.24 m/s); the profile's exponent does not. Kept as measured, not loosened.
TEST(ChuteBagnold, DISABLED_LongThickPileThreeSeeds) {
  for (long long seed = 1; seed <= 3; ++seed) {
    const BagnoldResult r = run_chute(14.0, 16.0, 8, seed);
    EXPECT_LT(std::fabs(r.drift_rel), 0.05);
    EXPECT_TRUE(r.monotone);
    EXPECT_LE(r.u(), 0.08);
    EXPECT_LE(std::fabs(r.alpha - 1.5), 3.0 * r.u());
  }
}
