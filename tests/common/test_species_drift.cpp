// The per-cell segregation drift (diagnostics/species_drift.hpp): the transverse flow cancels in
// w_s, a prescribed species drift is recovered, diffusion in a concentration gradient adds no drift,
// periodic binning, and the degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "granrt/diagnostics/species_drift.hpp"

using granrt::diag::GrainDisplacement;
using granrt::diag::Grid;

namespace {

constexpr double kPi = std::numbers::pi;

// Grains advected by a roll flow (the same displacement for both species of a cell, as the
// transverse flow moves a cell's grains together) plus the continuum's species drifts
// w_l = w_s (1 - c), w_sm = -w_s c: w_large - w_small = w_s in every cell, whatever the rolls.
TEST(SpeciesDrift, RollsCancelAndThePrescribedDriftIsRecovered) {
  const Grid g{16, 6, 0.16, 0.06};
  const double dt = 0.5, ws = 2e-4, c = 0.3, wroll = 5e-3;
  std::vector<GrainDisplacement> grains;
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) {
      const double wc = wroll * std::cos(2 * kPi * g.x(i) / g.W) * std::sin(kPi * g.z(k) / g.H);
      const double uc = -wroll * std::sin(2 * kPi * g.x(i) / g.W) * std::cos(kPi * g.z(k) / g.H);
      for (int n = 0; n < 10; ++n) {
        const bool large = n < 3;  // c = 0.3 by number (one size per species here)
        const double x0 = (i + 0.05 + 0.09 * n) * g.dx(), z0 = (k + 0.5) * g.dz();
        const double drift = large ? ws * (1 - c) : -ws * c;
        grains.push_back({x0, z0, uc * dt, (wc + drift) * dt, large});
      }
    }
  const auto d = granrt::diag::species_drift(grains, g, dt);
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) {
      const auto r = granrt::diag::relative_drift(d, i, k);
      EXPECT_NEAR(r.w_s, ws, 1e-15);
      EXPECT_NEAR(r.weight, 3.0 * 7.0 / 10.0, 1e-15);
      EXPECT_EQ(d.n_large(i, k), 3);
      EXPECT_EQ(d.n_small(i, k), 7);
      // Every grain of a species moves alike in its cell: no spreading, however strong the roll.
      EXPECT_LT(d.Dz_large(i, k), 1e-20);
      EXPECT_LT(d.Dz_small(i, k), 1e-20);
      EXPECT_LT(d.Dx_large(i, k), 1e-20);
      EXPECT_LT(d.Dx_small(i, k), 1e-20);
    }
}

// Pure random walks (no drift) with many more large grains at the top than at the bottom: the
// Fickian flux this makes moves no grain on average, so the measured w_s is zero within its
// standard error (and the mean over the column far below the displacement noise).
TEST(SpeciesDrift, DiffusionInAGradientAddsNoDrift) {
  const Grid g{4, 8, 0.04, 0.08};
  const double dt = 0.5, step = 1e-3;  // rms displacement per interval (m)
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0, g.W), uz(0, g.H), u01(0, 1);
  std::normal_distribution<double> nz(0, step);
  std::vector<GrainDisplacement> grains;
  for (int n = 0; n < 400000; ++n) {
    const double z0 = uz(rng);
    grains.push_back({ux(rng), z0, nz(rng), nz(rng), u01(rng) < z0 / g.H});  // c rises linearly with z
  }
  const auto d = granrt::diag::species_drift(grains, g, dt);
  double sw = 0, swx = 0;
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) {
      const auto r = granrt::diag::relative_drift(d, i, k);
      sw += r.weight;
      swx += r.weight * r.w_s;
    }
  const double mean = swx / sw, se = step / dt / std::sqrt(sw);
  EXPECT_LT(std::abs(mean), 4 * se) << "mean w_s " << mean << " m/s, standard error " << se;
  EXPECT_LT(se, 1e-5);  // the test can see a drift of 4e-5 m/s (0.02 of the step per interval)
  // The spreading is the random walk's: D = step^2 / (2 dt) for both species in every cell,
  // pooled with weights n - 1; the unbiased within-cell variance has relative error sqrt(2 / sum(n - 1)).
  for (const int which : {0, 1, 2, 3}) {
    const bool large = which % 2 == 0;
    const auto& D = which == 0 ? d.Dz_large : which == 1 ? d.Dz_small : which == 2 ? d.Dx_large : d.Dx_small;
    const auto& n = large ? d.n_large : d.n_small;
    double sd = 0, sn = 0;
    for (std::size_t q = 0; q < g.size(); ++q)
      if (n.v[q] > 1) {
        sd += (n.v[q] - 1) * D.v[q];
        sn += n.v[q] - 1;
      }
    const double D_exact = step * step / (2 * dt);
    EXPECT_NEAR(sd / sn, D_exact, 4 * D_exact * std::sqrt(2 / sn)) << (large ? "large" : "small") << (which < 2 ? " z" : " x");
  }
}

// A drift far larger than the spread (a grain carried 0.3 m while spreading by 1e-5 m): the
// variance is taken about shifted sums, so the spread survives the cancellation.
TEST(SpeciesDrift, DiffusivityIsExactUnderALargeCommonDrift) {
  const Grid g{1, 1, 0.01, 0.01};
  const double dt = 0.5;
  std::vector<GrainDisplacement> grains;
  const double dz[] = {-1e-5, 0.0, 1e-5, 2e-5};  // mean 5e-6, sum of squares about it 5e-10
  for (const double e : dz) grains.push_back({0.005, 0.005, -0.2 + 2 * e, 0.3 + e, true});
  grains.push_back({0.005, 0.005, 0.0, 0.1, false});  // one small grain: no variance
  const auto d = granrt::diag::species_drift(grains, g, dt);
  EXPECT_NEAR(d.Dz_large(0, 0), 5e-10 / (3 * 2 * dt), 1e-9 * 5e-10 / (3 * 2 * dt));
  EXPECT_NEAR(d.Dx_large(0, 0), 4 * 5e-10 / (3 * 2 * dt), 1e-9 * 4 * 5e-10 / (3 * 2 * dt));
  EXPECT_EQ(d.Dz_small(0, 0), 0.0);
  EXPECT_NEAR(d.w_large(0, 0), (0.3 + 5e-6) / dt, 1e-15);
}

TEST(SpeciesDrift, PeriodicImagesBinIntoTheirCellAndOutsideGrainsAreLeftOut) {
  const Grid g{4, 2, 0.4, 0.2};
  std::vector<GrainDisplacement> grains = {
      {0.05 + 0.4, 0.05, 0, 0.01, true},   // one period to the right: cell (0, 0)
      {0.05 - 0.8, 0.05, 0, 0.03, true},   // two periods to the left: cell (0, 0)
      {0.35, 0.15, 0, -0.02, false},       // cell (3, 1)
      {0.35, 0.25, 0, 1.0, false},         // above the grid
      {0.35, -0.01, 0, 1.0, true},         // below the bed
  };
  const auto d = granrt::diag::species_drift(grains, g, 2.0);
  EXPECT_EQ(d.n_large(0, 0), 2);
  EXPECT_NEAR(d.w_large(0, 0), 0.02 / 2.0, 1e-15);
  EXPECT_EQ(d.n_small(3, 1), 1);
  EXPECT_NEAR(d.w_small(3, 1), -0.01, 1e-15);
  double total = 0;
  for (double v : d.n_large.v) total += v;
  for (double v : d.n_small.v) total += v;
  EXPECT_EQ(total, 3);
  EXPECT_EQ(granrt::diag::relative_drift(d, 0, 0).weight, 0);  // no small grain there: undefined
}

TEST(SpeciesDrift, NoIntervalGivesZeroFieldsAndAnEmptyGridIsRefused) {
  const Grid g{2, 2, 1, 1};
  const auto d = granrt::diag::species_drift({{0.1, 0.1, 0, 1, true}}, g, 0.0);
  for (double v : d.n_large.v) EXPECT_EQ(v, 0);
  for (double v : d.w_large.v) EXPECT_EQ(v, 0);
  EXPECT_THROW(granrt::diag::species_drift({}, Grid{0, 2, 1, 1}, 1.0), std::invalid_argument);
}

}  // namespace

namespace {

// Two frames of the same grains (a LAMMPS dump series sorted by id): a grain that crossed the
// periodic boundary moves by its short displacement, base grains are left out, and frames that do
// not match are refused.
TEST(FrameDisplacements, MinimumImageAcrossThePeriodAndNoBaseGrains) {
  granrt::diag::ParticleFrame a, b;
  a.x = {0.395, 0.2, 0.1};
  a.z = {0.01, 0.02, 0.0};
  a.species = {1, 0, 2};
  b = a;
  b.x = {0.003, 0.19, 0.1};  // grain 0 crossed x = W = 0.4 moving +0.008
  b.z = {0.012, 0.018, 0.0};
  const auto d = granrt::diag::frame_displacements(a, b, 0.4);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].dx, 0.008, 1e-15);
  EXPECT_NEAR(d[0].dz, 0.002, 1e-15);
  EXPECT_TRUE(d[0].large);
  EXPECT_NEAR(d[1].dx, -0.01, 1e-15);
  EXPECT_NEAR(d[1].dz, -0.002, 1e-15);
  EXPECT_FALSE(d[1].large);
  granrt::diag::ParticleFrame fewer = b;
  fewer.x.pop_back();
  fewer.z.pop_back();
  fewer.species.pop_back();
  EXPECT_THROW(granrt::diag::frame_displacements(a, fewer, 0.4), std::invalid_argument);
  granrt::diag::ParticleFrame swapped = b;
  swapped.species = {0, 1, 2};
  EXPECT_THROW(granrt::diag::frame_displacements(a, swapped, 0.4), std::invalid_argument);
}

}  // namespace
