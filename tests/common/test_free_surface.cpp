// The free surface over the bands (free_surface.hpp): the height found from phi, the statistics
// of h against c_bar, and their window means.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "granrt/diagnostics/free_surface.hpp"
#include "granrt/diagnostics/particle_frame.hpp"
#include "test_support.hpp"

using namespace granrt::diag;

namespace {
constexpr double kPi = std::numbers::pi;

// phi of a packed bed phi0 below a surface h(x), smoothed by a Gaussian of width s in z:
// phi = phi0 erfc((z - h) / (sqrt 2 s)) / 2 (the coarse-grained top of a bed).
Field smoothed_bed(const Grid& g, double phi0, double s, const std::vector<double>& h) {
  Field f(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) f(i, k) = 0.5 * phi0 * std::erfc((g.z(k) - h[static_cast<size_t>(i)]) / (std::sqrt(2.0) * s));
  return f;
}

double max_error(const Grid& g, double s) {
  std::vector<double> h(static_cast<size_t>(g.nx));
  for (int i = 0; i < g.nx; ++i) h[static_cast<size_t>(i)] = 0.1 + 0.004 * std::sin(2 * kPi * g.x(i) / g.W);
  const auto found = free_surface_height(smoothed_bed(g, 0.6, s, h), 0.1);
  EXPECT_EQ(found.size(), h.size());
  double e = 0;
  for (size_t i = 0; i < h.size() && i < found.size(); ++i) e = std::max(e, std::fabs(found[i] - h[i]));
  return e;
}
}  // namespace

// The half-value crossing of a smoothed step is the step (erfc is odd about it); the linear
// interpolation between cell centres errs only at third order, because the profile has its
// inflection there: halving dz at fixed kernel width cuts the error by at least 4.
TEST(FreeSurface, FindsTheTopOfASmoothedBed) {
  Grid g;
  g.nx = 48;
  g.W = 0.48;
  g.H = 0.125;
  const double s = 0.005;
  g.nz = 25;  // dz = s
  const double coarse = max_error(g, s);
  g.nz = 50;
  const double fine = max_error(g, s);
  EXPECT_LT(coarse, 0.05 * s) << "dz = s";
  std::cout << "[free surface] max error " << coarse / s << " s at dz = s, " << fine / s << " s at dz = s/2\n";
  EXPECT_LT(fine, coarse / 4) << "coarse " << coarse << " m, fine " << fine << " m";
}

TEST(FreeSurface, NoSurfaceWhenTheGridDoesNotHoldTheFlow) {
  Grid g;
  g.nx = 8;
  g.nz = 10;
  g.W = 0.1;
  g.H = 0.1;
  Field full(g, 0.6);  // solid up to the top of the grid
  EXPECT_TRUE(free_surface_height(full, 0.08).empty());
  Field empty(g, 0.0);
  EXPECT_TRUE(free_surface_height(empty, 0.08).empty());
  EXPECT_THROW(free_surface_height(full, 0.0), std::invalid_argument);
}

// A bed of grains on a cubic lattice (spacing d) whose columns stand 16 or 18 layers high, in
// bands 16 d wide: through the DEM's own coarse-graining (analyze_frame, kernel width d) the
// surface is the top of the lattice cells, z = 16 d or 18 d, away from the band edges.
TEST(FreeSurface, ParticleBedThroughTheFrameDiagnostics) {
  const double d = 0.006, L = 8 * d;
  ParticleFrame f;
  f.density_small = f.density_large = 1000;
  f.L = L;
  const int nx = 64;
  for (int i = 0; i < nx; ++i) {
    const int layers = (i / 16) % 2 ? 18 : 16;
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < layers; ++k) {
        f.x.push_back((i + 0.5) * d);
        f.y.push_back((j + 0.5) * d);
        f.z.push_back((k + 0.5) * d);
        f.vx.push_back(0);
        f.vy.push_back(0);
        f.vz.push_back(0);
        f.radius.push_back(0.5 * d);
        f.species.push_back((i / 16) % 2);  // the tall bands are the large species (same size here)
      }
  }
  Grid g;
  g.nx = nx;
  g.nz = 25;
  g.W = nx * d;
  g.H = 25 * d;
  const FrameDiagnostics fd = analyze_frame(f, g, 16 * d, d);
  ASSERT_EQ(fd.surface_height.size(), static_cast<size_t>(nx));
  for (int i = 0; i < nx; ++i) {
    if (i % 16 < 4 || i % 16 >= 12) continue;  // within 4 d of a band edge the kernel mixes both
    const double top = ((i / 16) % 2 ? 18 : 16) * d;
    EXPECT_NEAR(fd.surface_height[static_cast<size_t>(i)], top, 0.05 * d) << "column " << i;
  }
  // The tall columns are the large-rich ones: the surface bulges over the large bands here.
  const SurfaceOverBands s = surface_over_bands(fd.surface_height, fd.c_bar);
  ASSERT_TRUE(s.defined);
  EXPECT_GT(s.correlation, 0.9);
  EXPECT_NEAR(s.band_dip_m, 2 * d, 0.3 * d);
}

// h = h0 - s (c_bar - <c_bar>) with c_bar = 0.5 + a sin(2 pi m x / W): slope -s, correlation -1,
// band dip -s a (mean of sin over its positive half minus over its negative half). With N cell
// centres per half period the mean of |sin| is 1 / (N sin(pi / (2 N))) (-> 2/pi).
TEST(FreeSurface, SurfaceOverBandsOfALinearDip) {
  const int nx = 96, m = 3, N = nx / (2 * m);
  const double a = 0.2, s = 0.01, h0 = 0.12;
  std::vector<double> c(nx), h(nx);
  for (int i = 0; i < nx; ++i) {
    c[static_cast<size_t>(i)] = 0.5 + a * std::sin(2 * kPi * m * (i + 0.5) / nx);
    h[static_cast<size_t>(i)] = h0 - s * (c[static_cast<size_t>(i)] - 0.5);
  }
  const SurfaceOverBands r = surface_over_bands(h, c);
  ASSERT_TRUE(r.defined);
  EXPECT_NEAR(r.slope_m, -s, 1e-12);
  EXPECT_NEAR(r.correlation, -1.0, 1e-12);
  const double mean_abs_sin = 1.0 / (N * std::sin(kPi / (2.0 * N)));
  EXPECT_NEAR(r.band_dip_m, -s * a * 2 * mean_abs_sin, 1e-12);
  EXPECT_NEAR(r.rms_m, s * a / std::sqrt(2.0), 1e-12);
  // A uniform c_bar: nothing to correlate, the rms is still the surface's.
  const std::vector<double> flat(nx, 0.5);
  const SurfaceOverBands u = surface_over_bands(h, flat);
  EXPECT_FALSE(u.defined);
  EXPECT_NEAR(u.rms_m, r.rms_m, 1e-15);
  EXPECT_FALSE(surface_over_bands(h, std::vector<double>(nx - 1, 0.5)).defined);
}

// 41 snapshots 0.5 s apart of a fixed dip plus grain-rough noise sigma per column: the window
// mean of the band dip is within 4 of its standard errors of the truth, and the standard error
// is the scatter of the difference of two band means of nx/2 noisy columns over 41 snapshots,
// sigma sqrt(4/nx) / sqrt(41), within 40 % (the estimate from 41 samples scatters by 11 %).
TEST(FreeSurface, WindowedSurfaceAveragesTheNoise) {
  const int nx = 80, n = 41;
  const double a = 0.2, s = 0.005, sigma = 0.002;
  testsupport::GaussianNoise noise(7);
  std::vector<double> t;
  std::vector<std::vector<double>> h, c;
  for (int j = 0; j < n; ++j) {
    t.push_back(0.5 * j);
    std::vector<double> cj(nx), hj(nx);
    for (int i = 0; i < nx; ++i) {
      cj[static_cast<size_t>(i)] = 0.5 + a * std::cos(2 * kPi * 2 * (i + 0.5) / nx);
      hj[static_cast<size_t>(i)] = 0.12 - s * (cj[static_cast<size_t>(i)] - 0.5) + sigma * noise();
    }
    c.push_back(cj);
    h.push_back(hj);
  }
  NoiseWindow w;
  w.width_s = 20.0;
  const WindowedSurface ws = windowed_surface(t, h, c, 10.0, w);
  EXPECT_EQ(ws.snapshots, n);
  EXPECT_TRUE(ws.noise_known);
  const int N = nx / 4;  // cell centres per half period
  const double dip = -s * a * 2 / (N * std::sin(kPi / (2.0 * N)));
  EXPECT_NEAR(ws.band_dip_m, dip, 4 * ws.band_dip_standard_error_m);
  const double expected_se = sigma * std::sqrt(4.0 / nx) / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(ws.band_dip_standard_error_m, expected_se, 0.4 * expected_se);
  // The correlation of a signal of rms s a / sqrt 2 under noise sigma: -rms / sqrt(rms^2 + sigma^2).
  const double rms = s * a / std::sqrt(2.0);
  EXPECT_NEAR(ws.correlation, -rms / std::hypot(rms, sigma), 4 * ws.correlation_standard_error + 0.01);
  // Outside the run: an empty window.
  EXPECT_EQ(windowed_surface(t, h, c, 40.0, w).snapshots, 0);
  EXPECT_THROW(windowed_surface(t, h, std::vector<std::vector<double>>(n - 1), 2.5, w), std::invalid_argument);
}
