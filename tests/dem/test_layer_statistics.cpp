// Layer statistics (dem/layer_statistics.hpp): the solid volume of a layer is the exact overlap
// of the grains with it.
//
//  1. sphere_slab_volume against geometry: slabs partitioning a sphere add up to 4/3 pi r^3 (to
//     round-off), a plane through the centre halves it, a slab of the cap has the cap volume
//     pi h^2 (3 r - h) / 3, and a thin slab equals pi ((r^2 - z^2) dz - dz^3 / 12).
//  2. On a settled bidisperse bed (R_d = 2, so a large grain spans 2-3 layers of thickness
//     d_small): sum_k phi_k V_layer equals the solid volume of the moving grains above z = 0 to round-off
//     (no grain lost or counted twice), and the large-grain volume sum_k c_k phi_k V_layer equals
//     the large grains' volume the same way.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"
#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/layer_statistics.hpp"

using namespace granrt::dem;

TEST(LayerStatistics, SphereSlabVolumeIsExact) {
  const double r = 0.7, zc = 0.3, V = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  double sum = 0;
  for (int k = -3; k < 5; ++k) sum += sphere_slab_volume(zc, r, 0.25 * k, 0.25 * (k + 1));
  EXPECT_NEAR(sum, V, 1e-14 * V);
  EXPECT_NEAR(sphere_slab_volume(zc, r, -10, zc), 0.5 * V, 1e-14 * V);
  const double h = 0.2;  // cap of height h at the top
  EXPECT_NEAR(sphere_slab_volume(zc, r, zc + r - h, 10), std::numbers::pi * h * h * (3 * r - h) / 3, 1e-14 * V);
  const double dz = 1e-4, z = 0.35;
  // The midpoint rule plus its exact error for a quadratic integrand: pi ((r^2 - z^2) dz - dz^3 / 12).
  EXPECT_NEAR(sphere_slab_volume(zc, r, zc + z - dz / 2, zc + z + dz / 2),
              std::numbers::pi * ((r * r - z * z) * dz - dz * dz * dz / 12), 1e-12 * std::numbers::pi * r * r * dz);
  EXPECT_EQ(sphere_slab_volume(zc, r, zc + r, zc + r + 1), 0.0);
  EXPECT_EQ(sphere_slab_volume(zc, r, 5, 6), 0.0);
}

TEST(LayerStatistics, LayerVolumesAddUpToTheGrains) {
  granrt::Case c;
  c.set("geometry.W", 8.0);
  c.set("geometry.L", 8.0);
  c.set("geometry.H", 6.0);
  c.set("material.size_ratio", 2.0);
  c.set("material.density_ratio", 1.5);
  c.set("initial.seed", 5LL);
  c.set("dem.threads", 1LL);
  DemParameters p = DemParameters::from_case(c);
  Engine e(p);
  e.prepare();
  e.step(0);
  const Particles& q = e.particles();
  double z_top = 0;
  for (std::size_t i = 0; i < q.n_moving; ++i) z_top = std::max(z_top, q.z[i] + q.radius[i]);
  z_top *= 1.05;  // every grain lies wholly inside the layered height
  const int n = static_cast<int>(std::ceil(z_top / p.species[kSmall].diameter));
  LayerStatistics L(p, z_top, n);
  L.record(e.time(), e, e.contact_moments());
  const double Vl = p.W * p.L * z_top / n;
  double V = 0, Vlarge = 0;
  for (std::size_t i = 0; i < q.n_moving; ++i) {
    // Grains nestled between the base grains reach below z = 0, outside the layers: minus that cap.
    const double r = q.radius[i], h = std::max(0.0, r - q.z[i]);
    const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r - std::numbers::pi * h * h * (3 * r - h) / 3;
    V += v;
    if (q.species[i] == kLarge) Vlarge += v;
  }
  ASSERT_GT(Vlarge, 0.0);
  const auto phi = L.row("all", "phi", 0), cc = L.row("all", "c", 0), phil = L.row("large", "phi", 0);
  double sum = 0, sum_large = 0, sum_large_c = 0;
  for (int k = 0; k < n; ++k) {
    sum += phi[k] * Vl;
    sum_large += phil[k] * Vl;
    sum_large_c += cc[k] * phi[k] * Vl;
  }
  EXPECT_NEAR(sum, V, 1e-12 * V);
  EXPECT_NEAR(sum_large, Vlarge, 1e-12 * V);
  EXPECT_NEAR(sum_large_c, Vlarge, 1e-12 * V);
}
