// Initial concentration field (initial_condition.hpp): the seeded noise of both starts.
//
// 1. Two-layer start: the noise displaces the interface by noise H r(x), r mean-free uniform in
//    [-1, 1]. The depth average c_bar(x) = 1 - z_i(x)/H then has lateral rms noise/sqrt(3)
//    (sample estimate over nx columns: relative standard error ~ 0.9/sqrt(nx) for the uniform
//    distribution), its mean is the noise-free value to round-off, c stays in [0, 1], and the
//    seed changes the realisation. Before, a noise of c itself was clipped to nothing where
//    c = 0 or 1, and a sharp two-layer start had lateral rms 0: no seed for the instability.
// 2. Homogeneous start: per-cell noise of c, mean-free, bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "granrt/case.hpp"
#include "granrt/continuum/initial_condition.hpp"
#include "granrt/diagnostics/segregation.hpp"

using granrt::diag::Grid;

namespace {
granrt::Case make_case(const std::string& kind, double noise, int seed, double smoothing = 0.0) {
  const std::string text = "[geometry]\nH = 20\nW = 200\n[initial]\nkind = \"" + kind + "\"\nnoise = " +
                           std::to_string(noise) + "\nseed = " + std::to_string(seed) +
                           "\nsmoothing_width = " + std::to_string(smoothing) + "\n";
  return granrt::parse_case_text(text, "initial-condition-test");
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
}  // namespace

TEST(InitialCondition, TwoLayerNoiseDisplacesTheInterface) {
  const int nx = 256, nz = 16;
  const double noise = 1e-3;
  for (double smoothing : {0.0, 2.0}) {
    const auto c = make_case("two_layer", noise, 1, smoothing);
    const Grid g{nx, nz, 200 * c.length_unit_m(), 20 * c.length_unit_m()};
    const auto f = granrt::continuum::initial_concentration(c, g);
    const auto f0 = granrt::continuum::initial_concentration(make_case("two_layer", 0.0, 1, smoothing), g);
    const auto cbar = granrt::diag::depth_average(f);
    const auto cbar0 = granrt::diag::depth_average(f0);
    const double A = granrt::diag::lateral_rms(cbar);
    const double expected = noise / std::sqrt(3.0);
    std::printf("smoothing %.1f d: lateral rms %.4e (expected %.4e), noise-free %.1e\n", smoothing, A, expected,
                granrt::diag::lateral_rms(cbar0));
    EXPECT_LT(granrt::diag::lateral_rms(cbar0), 1e-15);  // round-off only
    EXPECT_NEAR(A, expected, 4 * 0.9 / std::sqrt(nx) * expected);  // 4 standard errors
    EXPECT_NEAR(mean(f.v), mean(f0.v), 1e-14);                      // amount of large grains unchanged
    EXPECT_GE(*std::min_element(f.v.begin(), f.v.end()), 0.0);
    EXPECT_LE(*std::max_element(f.v.begin(), f.v.end()), 1.0);
    // Another seed: another realisation of the same amplitude.
    const auto f2 = granrt::continuum::initial_concentration(make_case("two_layer", noise, 2, smoothing), g);
    const auto cbar2 = granrt::diag::depth_average(f2);
    EXPECT_NE(cbar2, cbar);
    EXPECT_NEAR(granrt::diag::lateral_rms(cbar2), expected, 4 * 0.9 / std::sqrt(nx) * expected);
  }
}

TEST(InitialCondition, HomogeneousNoiseIsMeanFreeAndBounded) {
  const int nx = 64, nz = 16;
  const double noise = 1e-2;
  const auto c = make_case("homogeneous", noise, 3);
  const Grid g{nx, nz, 200 * c.length_unit_m(), 20 * c.length_unit_m()};
  const auto f = granrt::continuum::initial_concentration(c, g);
  EXPECT_NEAR(mean(f.v), 0.5, 1e-14);
  double var = 0;
  for (double x : f.v) var += (x - 0.5) * (x - 0.5);
  const double rms = std::sqrt(var / f.v.size());
  // Uniform in [-noise, noise]: rms noise/sqrt(3); sample of nx nz = 1024 cells.
  EXPECT_NEAR(rms, noise / std::sqrt(3.0), 4 * 0.9 / std::sqrt(nx * nz) * noise / std::sqrt(3.0));
  // r = U - mean(U): |r| <= 1 + |mean(U)|; the sample mean of 1024 uniforms has standard
  // deviation 1/sqrt(3 * 1024) = 0.018, so 1.1 noise is 5.5 of them.
  EXPECT_LE(*std::max_element(f.v.begin(), f.v.end()), 0.5 + 1.1 * noise);
  EXPECT_GE(*std::min_element(f.v.begin(), f.v.end()), 0.5 - 1.1 * noise);
}
