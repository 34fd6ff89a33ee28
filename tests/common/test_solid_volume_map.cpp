// Mapping a coarse-grained particle state onto the flow-depth grid by solid volume
// (diagnostics/solid_volume_map.hpp): exact for piecewise-constant phi and c, conservative.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "granrt/diagnostics/solid_volume_map.hpp"

using namespace granrt::diag;

namespace {
Grid grid(int nx, int nz, double W, double H) {
  Grid g;
  g.nx = nx;
  g.nz = nz;
  g.W = W;
  g.H = H;
  return g;
}
}  // namespace

TEST(SolidVolumeMap, UniformPackingOnTheSameGridIsTheIdentity) {
  const Grid g = grid(8, 10, 0.4, 0.1);
  Field c(g), phi(g, 0.6);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (double& x : c.v) x = U(rng);
  const Field m = map_by_solid_volume(c, phi, g);
  for (size_t n = 0; n < c.v.size(); ++n) EXPECT_NEAR(m.v[n], c.v[n], 1e-12) << n;
}

// A dilated DEM-like column: grains (phi = 0.6) in the lowest 16 of 25 cells, a half-filled
// cell above them and air; large grains (c = 1) in the upper 5 grain-filled cells. The solids
// are 16 * 0.6 + 0.3 = 9.9 cell-heights; the large ones 3 + 0.3 = 3.3 of them, the top third.
// On a 6-cell flow-depth grid: the top 2 cells are large, the lower 4 small, exactly.
TEST(SolidVolumeMap, DilatedBedWithAirAboveMapsItsLayersByTheirSolids) {
  const Grid src = grid(1, 25, 1.0, 25.0);
  Field c(src), phi(src);
  for (int k = 0; k < 16; ++k) phi(0, k) = 0.6, c(0, k) = k >= 11 ? 1.0 : 0.0;
  phi(0, 16) = 0.3;
  c(0, 16) = 1.0;
  const Field m = map_by_solid_volume(c, phi, grid(1, 6, 1.0, 1.0));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(m(0, k), k >= 4 ? 1.0 : 0.0, 1e-12) << k;
}

// Packing that varies with height (denser at the base): a linear c(S) in the solid coordinate
// is recovered as the exact cell averages on the target grid, wherever the source cells fall.
TEST(SolidVolumeMap, VaryingPackingIsFollowedExactly) {
  const Grid src = grid(1, 40, 1.0, 40.0);
  Field c(src), phi(src);
  double S_tot = 0;
  for (int k = 0; k < 40; ++k) S_tot += phi(0, k) = 0.64 - 0.004 * k;
  // c is constant per source cell; its value is c(S) = S / S_tot at the cell's solid midpoint,
  // so the large volume below S is piecewise linear; the target average over [S0, S1] is then
  // computed from the same piecewise-linear L(S) by hand.
  std::vector<double> Sb(41, 0.0), Lb(41, 0.0);
  for (int k = 0; k < 40; ++k) {
    Sb[k + 1] = Sb[k] + phi(0, k);
    c(0, k) = 0.5 * (Sb[k] + Sb[k + 1]) / S_tot;
    Lb[k + 1] = Lb[k] + phi(0, k) * c(0, k);
  }
  auto L_of_S = [&](double s) {
    int k = 0;
    while (k < 39 && Sb[k + 1] < s) ++k;
    return Lb[k] + c(0, k) * (s - Sb[k]);
  };
  const int nz = 7;  // not commensurate with the 40 source cells
  const Field m = map_by_solid_volume(c, phi, grid(1, nz, 1.0, 1.0));
  for (int k = 0; k < nz; ++k) {
    const double s0 = S_tot * k / nz, s1 = S_tot * (k + 1) / nz;
    EXPECT_NEAR(m(0, k), (L_of_S(s1) - L_of_S(s0)) / (s1 - s0), 1e-12) << k;
    EXPECT_NEAR(m(0, k), (k + 0.5) / nz, 0.01) << k;  // and close to the linear profile itself
  }
}

// Random states on an 80-column DEM grid onto 64 columns: the large fraction of the solids is
// carried exactly, pure cells stay pure, values stay in [0, 1].
TEST(SolidVolumeMap, ConservesTheLargeFractionOfTheSolidsAcrossUnequalGrids) {
  const Grid src = grid(80, 25, 0.48, 0.15), dst = grid(64, 16, 0.48, 0.12);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Field c(src), phi(src);
    for (int i = 0; i < src.nx; ++i) {
      const int top = 18 + static_cast<int>(4 * U(rng));  // columns of different heights
      for (int k = 0; k < top; ++k) {
        phi(i, k) = 0.55 + 0.1 * U(rng);
        c(i, k) = U(rng) < 0.2 ? 0.0 : U(rng);
      }
    }
    const Field m = map_by_solid_volume(c, phi, dst);
    double mean = 0;
    for (double x : m.v) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
      mean += x / static_cast<double>(m.v.size());
    }
    EXPECT_NEAR(mean, solid_large_fraction(c, phi), 1e-12) << trial;
  }
  // A pure two-layer state stays pure (the conservation correction acts on mixed cells only).
  Field c(src), phi(src, 0.6);
  for (int i = 0; i < src.nx; ++i)
    for (int k = 0; k < src.nz; ++k) c(i, k) = k >= 15 ? 1.0 : 0.0;
  const Field m = map_by_solid_volume(c, phi, grid(64, 10, 0.48, 0.12));
  for (int i = 0; i < 64; ++i)
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(m(i, k), k >= 6 ? 1.0 : 0.0, 1e-12);
}

TEST(SolidVolumeMap, RefusesAnEmptyColumnAndAnotherWidth) {
  const Grid src = grid(4, 5, 1.0, 1.0);
  Field c(src, 0.5), phi(src, 0.6);
  EXPECT_THROW(map_by_solid_volume(c, phi, grid(4, 5, 2.0, 1.0)), std::invalid_argument);
  for (int k = 0; k < 5; ++k) phi(2, k) = 0.0;
  EXPECT_THROW(map_by_solid_volume(c, phi, grid(4, 5, 1.0, 1.0)), std::invalid_argument);
}
