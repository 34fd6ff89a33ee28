// Concentration bands and their tracking (bands.hpp) on synthetic c_bar(x, t).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "granrt/diagnostics/bands.hpp"
#include "test_support.hpp"

using namespace granrt::diag;

namespace {
constexpr double kPi = std::numbers::pi;

std::vector<double> cosine(int nx, double W, int n, double a, double x0 = 0.0) {
  std::vector<double> c(static_cast<size_t>(nx));
  for (int i = 0; i < nx; ++i) c[static_cast<size_t>(i)] = 0.5 + a * std::cos(2 * kPi * n * ((i + 0.5) * W / nx - x0) / W);
  return c;
}

// Two Gaussian large-rich bumps at W/2 -+ sep/2 on a uniform background.
std::vector<double> two_bumps(int nx, double W, double sep, double sigma, double a) {
  std::vector<double> c(static_cast<size_t>(nx));
  for (int i = 0; i < nx; ++i) {
    const double x = (i + 0.5) * W / nx;
    double v = 0.3;
    for (double xc : {0.5 * W - 0.5 * sep, 0.5 * W + 0.5 * sep}) v += a * std::exp(-0.5 * std::pow((x - xc) / sigma, 2));
    c[static_cast<size_t>(i)] = v;
  }
  return c;
}
}  // namespace

TEST(Bands, CosineGivesNBandsOfEachSenseOfWidthWOver2n) {
  const double W = 0.4;
  for (int n : {1, 2, 3, 5}) {
    for (int nx : {200, 8 * n * 5}) {  // the second grid puts cell centres on the zero crossings
      const auto c = cosine(nx, W, n, 0.2);
      const auto all = find_bands(c, W);
      ASSERT_EQ(all.size(), static_cast<size_t>(2 * n)) << "n = " << n << ", nx = " << nx;
      double total = 0;
      for (const auto& b : all) {
        EXPECT_NEAR(b.width_m, W / (2 * n), 1e-4 * W) << "n = " << n << ", nx = " << nx;
        total += b.width_m;
      }
      EXPECT_NEAR(total, W, 1e-12);
      const auto rich = large_rich_bands(c, W);
      ASSERT_EQ(rich.size(), static_cast<size_t>(n));
      EXPECT_NEAR(band_wavelength(rich, W), W / n, 1e-12);
      // Large-rich centres at the maxima x = m W / n (m = 0 sits across x = 0).
      for (int m = 0; m < n; ++m) {
        double best = W;
        for (const auto& b : rich) best = std::min(best, periodic_distance(b.centre_m, m * W / n, W));
        EXPECT_LT(best, 1e-4 * W) << "n = " << n << ", maximum " << m;
      }
      for (const auto& b : rich) EXPECT_NEAR(b.amplitude, 0.2, 0.2 * (1 - std::cos(kPi / nx * 2 * n)));
    }
  }
}

TEST(Bands, ABandAcrossXZeroIsOneBand) {
  const double W = 1.0;
  const int nx = 100;
  // One large-rich band on (-0.15, 0.35): centre 0.1, across the seam.
  const auto c = cosine(nx, W, 1, 0.1, 0.1);
  const auto rich = large_rich_bands(c, W);
  ASSERT_EQ(rich.size(), 1u);
  EXPECT_NEAR(rich[0].centre_m, 0.1, 1e-4);
  EXPECT_NEAR(rich[0].width_m, 0.5, 1e-4);
  const auto all = find_bands(c, W);
  ASSERT_EQ(all.size(), 2u);
  // A band centred exactly on the seam: centre 0 (or W), one band.
  const auto seam = large_rich_bands(cosine(nx, W, 1, 0.1), W);
  ASSERT_EQ(seam.size(), 1u);
  EXPECT_LT(periodic_distance(seam[0].centre_m, 0.0, W), 1e-9);
  EXPECT_GE(seam[0].centre_m, 0.0);
  EXPECT_LT(seam[0].centre_m, W);
}

TEST(Bands, UniformHasNoBandsAndNoiseDoesNotSplitThem) {
  EXPECT_TRUE(find_bands(std::vector<double>(64, 0.5), 1.0).empty());
  std::vector<double> rounded(64, 0.1);
  for (size_t i = 0; i < rounded.size(); i += 3) rounded[i] += 1e-16;
  EXPECT_TRUE(find_bands(rounded, 1.0).empty());
  auto c = cosine(256, 1.0, 3, 0.1);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);  // 1 % of the amplitude
  for (auto& v : c) v += noise(rng);
  EXPECT_EQ(large_rich_bands(c, 1.0).size(), 3u);
  EXPECT_EQ(find_bands(c, 1.0).size(), 6u);
}

TEST(Bands, OneSidedProfileStillHasBothSenses) {
  // A narrow tall peak over a broad shallow deficit: the deficit is below the neutral threshold
  // everywhere but is still the large-poor band.
  const int nx = 200;
  std::vector<double> c(nx, 0.5);
  for (int i = 90; i < 110; ++i) c[static_cast<size_t>(i)] = 1.0;
  const auto all = find_bands(c, 1.0);
  ASSERT_EQ(all.size(), 2u);
  const auto rich = large_rich_bands(c, 1.0);
  ASSERT_EQ(rich.size(), 1u);
  EXPECT_NEAR(rich[0].centre_m, 0.5, 1e-9);
  EXPECT_NEAR(rich[0].width_m, 0.1, 1e-2);
}

TEST(BandTracker, TwoApproachingBandsMergeOnceAtTheRightTime) {
  const double W = 1.0, sigma = 0.05, a = 0.4;
  const int nx = 200;
  // Separation per time; the dip between the bumps rises above the mean between t = 4 and t = 5.
  const std::vector<double> sep = {0.40, 0.36, 0.32, 0.28, 0.24, 0.12, 0.08, 0.04, 0.0};
  BandTracker tr(W);
  for (size_t j = 0; j < sep.size(); ++j) tr.add(static_cast<double>(j), two_bumps(nx, W, sep[j], sigma, a), 0.9 - 0.01 * j);
  ASSERT_EQ(tr.merges().size(), 1u);
  const MergeEvent& e = tr.merges()[0];
  EXPECT_DOUBLE_EQ(e.time_s, 5.0);
  EXPECT_DOUBLE_EQ(e.previous_time_s, 4.0);
  EXPECT_EQ(e.merged_ids.size(), 2u);
  EXPECT_EQ(e.count_before, 2);
  EXPECT_EQ(e.count_after, 1);
  ASSERT_TRUE(e.si_before && e.si_after);
  EXPECT_NEAR(*e.si_before, 0.86, 1e-12);
  EXPECT_NEAR(*e.si_after, 0.85, 1e-12);
  EXPECT_EQ(tr.births(), 0);
  EXPECT_EQ(tr.deaths(), 0);
  EXPECT_EQ(tr.counts().front(), 2);
  EXPECT_EQ(tr.counts().back(), 1);
  EXPECT_DOUBLE_EQ(tr.wavelengths().front(), W / 2);
  EXPECT_DOUBLE_EQ(tr.wavelengths().back(), W);
  EXPECT_NEAR(tr.current()[0].centre_m, 0.5, 1e-9);
}

TEST(BandTracker, DriftingBandsAcrossTheSeamKeepTheirIds) {
  const double W = 1.0;
  BandTracker tr(W);
  std::vector<int> first_ids;
  for (int j = 0; j < 20; ++j) {
    tr.add(j * 0.1, cosine(120, W, 3, 0.1, 0.02 * j));  // drifts by 0.02 W per step (bands 1/6 W wide)
    if (j == 0) first_ids = tr.current_ids();
    ASSERT_EQ(tr.current().size(), 3u);
  }
  EXPECT_TRUE(tr.merges().empty());
  EXPECT_EQ(tr.births(), 0);
  EXPECT_EQ(tr.deaths(), 0);
  auto ids = tr.current_ids();
  std::sort(ids.begin(), ids.end());
  std::sort(first_ids.begin(), first_ids.end());
  EXPECT_EQ(ids, first_ids);
}

// A noise floor: cells within it are neutral, so noise neither makes nor splits bands.
TEST(Bands, NoiseFloorKeepsBandsAboveItAndDropsNoise) {
  const double W = 0.48;
  const int nx = 80;
  testsupport::GaussianNoise noise(5);
  // Two bands of amplitude 0.1 with noise of 0.01 per cell: the plain sign of d splits them
  // near the zero crossings; a floor of 4 x 0.01 does not.
  std::vector<double> c = cosine(nx, W, 2, 0.1);
  for (auto& v : c) v += 0.01 * noise();
  BandOptions floor;
  floor.noise_floor = 0.04;
  EXPECT_EQ(large_rich_bands(c, W, floor).size(), 2u);
  EXPECT_EQ(find_bands(c, W, floor).size(), 4u);
  // Pure noise below the floor: no bands at all; without it, many.
  std::vector<double> flat(static_cast<size_t>(nx));
  for (auto& v : flat) v = 0.5 + 0.01 * noise();
  EXPECT_TRUE(find_bands(flat, W, floor).empty());
  EXPECT_GT(large_rich_bands(flat, W).size(), 5u);
  // One large-rich band above the floor on a flat noisy background: one band of each sense.
  std::vector<double> one = flat;
  for (int i = 0; i < nx; ++i) one[static_cast<size_t>(i)] += 0.2 * std::exp(-0.5 * std::pow((i - 40) / 3.0, 2));
  const auto b = find_bands(one, W, floor);
  ASSERT_EQ(b.size(), 2u);
  const auto rich = large_rich_bands(one, W, floor);
  ASSERT_EQ(rich.size(), 1u);
  EXPECT_NEAR(rich[0].peak_m, 40.5 * W / nx, 2 * W / nx);
  // A floor below the relative threshold changes nothing.
  BandOptions tiny;
  tiny.noise_floor = 1e-6;
  EXPECT_EQ(find_bands(c, W, tiny).size(), find_bands(c, W).size());
}
