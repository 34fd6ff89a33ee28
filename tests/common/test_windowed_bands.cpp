// Bands of the time-averaged c_bar counted above its noise (windowed_bands.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granrt/diagnostics/windowed_bands.hpp"
#include "test_support.hpp"

using namespace granrt::diag;

namespace {
// n_rows rows 0.5 s apart of c_bar = 0.5 + a cos(2 pi n x / W) plus Gaussian noise sigma per cell.
struct Rows {
  std::vector<double> t;
  std::vector<std::vector<double>> c;
  std::vector<const std::vector<double>*> ptrs() const {
    std::vector<const std::vector<double>*> p;
    for (const auto& r : c) p.push_back(&r);
    return p;
  }
};
Rows noisy_bands(int nx, int n, double a, double sigma, int n_rows, uint64_t seed) {
  Rows r;
  testsupport::GaussianNoise noise(seed);
  for (int j = 0; j < n_rows; ++j) {
    r.t.push_back(0.5 * j);
    std::vector<double> row(static_cast<size_t>(nx));
    for (int i = 0; i < nx; ++i)
      row[static_cast<size_t>(i)] = 0.5 + a * std::cos(2 * std::numbers::pi * n * (i + 0.5) / nx) + sigma * noise();
    r.c.push_back(row);
  }
  return r;
}
}  // namespace

TEST(WindowedBands, RecoversBandsAndTheirNoise) {
  const double W = 0.48, sigma = 0.05;
  // Bands of amplitude 0.1: twice the single-row noise, 6.6 noise levels of the 11-row mean.
  const Rows r = noisy_bands(80, 2, 0.1, sigma, 21, 3);
  const WindowedBandReport b = windowed_bands(r.t, r.ptrs(), W, 5.0);
  ASSERT_EQ(b.rows, 11);
  ASSERT_TRUE(b.noise_known);
  const double expect = sigma / std::sqrt(11.0);
  EXPECT_NEAR(b.noise, expect, 0.1 * expect);
  ASSERT_EQ(b.large_rich.size(), 2u);
  EXPECT_EQ(b.bands.size(), 4u);
  for (const auto& x : b.large_rich) {
    const double d = std::min(periodic_distance(x.centre_m, 0.0, W), periodic_distance(x.centre_m, 0.5 * W, W));
    EXPECT_LT(d, 0.05 * W);
  }
  // A single row of the same c_bar: its plain bands are mostly noise.
  EXPECT_GT(large_rich_bands(r.c[0], W).size(), 4u);
}

TEST(WindowedBands, PureNoiseGivesNoBands) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Rows r = noisy_bands(80, 1, 0.0, 0.05, 11, seed);
    const WindowedBandReport b = windowed_bands(r.t, r.ptrs(), 0.48, 2.5);
    ASSERT_TRUE(b.noise_known);
    EXPECT_TRUE(b.bands.empty()) << "seed " << seed << ": " << b.bands.size() << " bands";
  }
}
