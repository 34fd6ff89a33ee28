// Initial concentration field (transport/initial_condition.hpp): the seeded noise of both starts.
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
#include <cstdio>
#include <numbers>
#include <numeric>

#include "granrt/case.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/errors.hpp"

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

// 3. The composition noise of finite grains (noise_kind = "grains"): per cell
//    var c = c (1 - c) [(1 - c) v_l + c v_s] / (phi dx dz L), so the spectrum of the depth
//    average, var a_m = 2 var_cell dx dz / (W H) per Fourier component, does not depend on the
//    grid; on grids so fine that the cell amplitude would leave [0, 1] the noise is drawn on
//    blocks with the same spectrum at larger scales.
namespace {
granrt::Case grain_case(int seed) {
  const std::string text = "[material]\nd_small = 0.006\nsize_ratio = 2.0\n[geometry]\nH = 20\nW = 80\nL = 10\n"
                           "[initial]\nkind = \"homogeneous\"\nnoise_kind = \"grains\"\nseed = " +
                           std::to_string(seed) + "\n";
  return granrt::parse_case_text(text, "grain-noise-test");
}
// Mean of |a_m|^2 / 2 (the variance per cos or sin component) over modes 1..8 of c_bar(x)
// (wavelengths W/8 = 10 d and longer: the scales of the instability, well above any block).
double mode_variance(const granrt::diag::Field& f) {
  const int nx = f.grid.nx, nz = f.grid.nz;
  std::vector<double> cbar(nx, 0.0);
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k) cbar[i] += f(i, k) / nz;
  double s = 0;
  int n = 0;
  for (int m = 1; m <= 8; ++m, ++n) {
    double a = 0, b = 0;
    for (int i = 0; i < nx; ++i) {
      const double kx = 2 * M_PI * m * (i + 0.5) / nx;
      a += 2.0 / nx * cbar[i] * std::cos(kx);
      b += 2.0 / nx * cbar[i] * std::sin(kx);
    }
    s += (a * a + b * b) / 2;
  }
  return s / n;
}
}  // namespace

TEST(InitialCondition, GrainNoiseHasTheGrainVarianceAndAGridIndependentSpectrum) {
  const double d = 0.006, phi = 0.6, c0 = 0.5, W = 80 * d, H = 20 * d, L = 10 * d;
  const double v_s = M_PI / 6 * d * d * d, v_l = 8 * v_s;
  const double K = c0 * (1 - c0) * ((1 - c0) * v_l + c0 * v_s) / (phi * L);  // var_cell dx dz, m^2
  const double expected_mode_var = 2 * K / (W * H);
  for (auto [nx, nz] : {std::pair{64, 16}, std::pair{256, 64}}) {
    const Grid g{nx, nz, W, H};
    double mv = 0, cell_var = 0;
    const int seeds = 200;
    for (int s = 1; s <= seeds; ++s) {
      const auto f = granrt::continuum::initial_concentration(grain_case(s), g, phi);
      EXPECT_NEAR(mean(f.v), c0, 1e-12);
      for (double x : f.v) {
        ASSERT_GE(x, 0.0);
        ASSERT_LE(x, 1.0);
        cell_var += (x - c0) * (x - c0) / (f.v.size() * seeds);
      }
      mv += mode_variance(f) / seeds;
    }
    // 200 seeds x 8 modes x 2 components: the mode variance to 2.5 % (chi^2); 4 sigma. (Blocks
    // of b cells lower mode m by sinc^2(pi m b / nx): 0.95 at m = 8 for the 4-cell blocks of
    // the 256-cell grid, 0.98 on average: inside the tolerance, and the price of staying in [0, 1].)
    const double n_samples = seeds * 8 * 2;
    std::printf("grain noise %d x %d: mode variance %.4g (expected %.4g), cell variance %.4g\n", nx, nz, mv,
                expected_mode_var, cell_var);
    EXPECT_NEAR(mv, expected_mode_var, 4 * std::sqrt(2 / n_samples) * expected_mode_var) << nx << " x " << nz;
    if (nx == 64) {
      // Cells of 1.25 d x 1.25 d x 10 d fit the amplitude (no blocks): the per-cell variance itself.
      EXPECT_NEAR(cell_var, K / (g.dx() * g.dz()), 0.05 * K / (g.dx() * g.dz()));
    } else {
      // Finer cells need blocks (4 x 4 here); the cell variance is then the block's, K / (b^2 dx dz).
      EXPECT_LT(cell_var, K / (g.dx() * g.dz()));
    }
  }
}

TEST(InitialCondition, GrainNoiseIsForTheHomogeneousStart) {
  EXPECT_THROW(granrt::parse_case_text("[initial]\nkind = \"two_layer\"\nnoise_kind = \"grains\"\n", "t"), granrt::InputError);
  // Without the bed's packing the grain noise cannot be sized.
  const Grid g{16, 8, 80 * 0.006, 20 * 0.006};
  EXPECT_THROW(granrt::continuum::initial_concentration(grain_case(1), g), granrt::InputError);
}

// 4. The two-layer start seeded in modes (noise_kind = "modes"): every lateral mode of c_bar with
//    wavelength >= H/4 (m = 1..floor(4 W/H), 40 of them for W = 10 H) has amplitude exactly
//    initial.noise, on a coarse and a fine grid alike, with the same phases; shorter modes are
//    not seeded; the amount of large grains is unchanged; a grid that does not resolve the seeded
//    modes, a too large amplitude or a homogeneous start is bad input.
TEST(InitialCondition, TwoLayerModesSeedDoesNotDependOnTheGrid) {
  const double noise = 2e-3;
  const auto c = granrt::parse_case_text("[geometry]\nH = 20\nW = 200\n[initial]\nkind = \"two_layer\"\nnoise_kind = "
                                         "\"modes\"\nnoise = 0.002\nseed = 3\n",
                                         "modes-test");
  const int M = 40;
  std::vector<std::vector<double>> amplitude, phase;
  for (int nx : {128, 512}) {
    const Grid g{nx, 16, 200 * c.length_unit_m(), 20 * c.length_unit_m()};
    const auto f = granrt::continuum::initial_concentration(c, g);
    const auto cbar = granrt::diag::depth_average(f);
    std::vector<double> a, p;
    for (int m = 1; m < nx / 2; ++m) {
      double re = 0, im = 0;
      for (int i = 0; i < nx; ++i) {
        re += cbar[static_cast<size_t>(i)] * std::cos(2 * std::numbers::pi * m * g.x(i) / g.W);
        im += cbar[static_cast<size_t>(i)] * std::sin(2 * std::numbers::pi * m * g.x(i) / g.W);
      }
      a.push_back(2 * std::hypot(re, im) / nx);
      p.push_back(std::atan2(im, re));
    }
    for (int m = 1; m <= M; ++m) EXPECT_NEAR(a[static_cast<size_t>(m - 1)], noise, 1e-12 * nx) << "nx " << nx << " m " << m;
    for (int m = M + 1; m < nx / 2; ++m) EXPECT_LT(a[static_cast<size_t>(m - 1)], 1e-13 * nx) << "nx " << nx << " m " << m;
    const auto f0 = granrt::continuum::initial_concentration(
        granrt::parse_case_text("[geometry]\nH = 20\nW = 200\n[initial]\nkind = \"two_layer\"\nnoise = 0\n", "t"), g);
    EXPECT_NEAR(mean(f.v), mean(f0.v), 1e-14);
    amplitude.push_back(a);
    phase.push_back(p);
  }
  for (int m = 1; m <= M; ++m) EXPECT_NEAR(phase[0][static_cast<size_t>(m - 1)], phase[1][static_cast<size_t>(m - 1)], 1e-9) << m;
  const Grid coarse{64, 16, 200 * c.length_unit_m(), 20 * c.length_unit_m()};  // resolves m <= 31 only
  EXPECT_THROW(granrt::continuum::initial_concentration(c, coarse), granrt::InputError);
  EXPECT_THROW(granrt::parse_case_text("[geometry]\nH = 20\nW = 200\n[initial]\nkind = \"two_layer\"\nnoise_kind = "
                                       "\"modes\"\nnoise = 0.02\n",
                                       "t"),
               granrt::InputError);  // 40 modes of 0.02 H: up to 0.8 H, out of the layer
  EXPECT_THROW(granrt::parse_case_text("[initial]\nkind = \"homogeneous\"\nnoise_kind = \"modes\"\n", "t"),
               granrt::InputError);
}
