// The local shear rate |dv/dz| of the field grid (diagnostics/shear_rate.hpp): exact for a linear
// profile in every row (central inside, one-sided at the bottom and top), second order for a
// Bagnold profile, 0 on a one-row grid.
#include <gtest/gtest.h>

#include <cmath>

#include "granrt/diagnostics/shear_rate.hpp"

using granrt::diag::Field;
using granrt::diag::Grid;

TEST(ShearRate, ExactForALinearProfileAndSecondOrderForBagnold) {
  const Grid g{3, 10, 0.3, 0.1};
  Field v(g);
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) v(i, k) = -7.0 * g.z(k) + 0.2;  // |dv/dz| = 7 everywhere
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) EXPECT_NEAR(granrt::diag::shear_rate(v, i, k), 7.0, 1e-12);
  // Bagnold: v = H^1.5 - (H - z)^1.5, dv/dz = 1.5 (H - z)^0.5; interior error O(dz^2).
  auto err = [](int nz) {
    const Grid gg{1, nz, 1.0, 1.0};
    Field b(gg);
    for (int k = 0; k < nz; ++k) b(0, k) = 1.0 - std::pow(1.0 - gg.z(k), 1.5);
    const int k = nz / 2;  // z = 0.5 + dz/2 (the same height on both grids up to dz/2)
    return std::fabs(granrt::diag::shear_rate(b, 0, k) - 1.5 * std::sqrt(1.0 - gg.z(k)));
  };
  EXPECT_LT(err(80) / err(40), 0.3);  // ~1/4
  EXPECT_EQ(granrt::diag::shear_rate(Field(Grid{2, 1, 1, 1}, 3.0), 0, 0), 0.0);
}
