// The downstream positions of the steady channel (channel/channel_positions.hpp) on synthetic station data
// whose answers are known: a linear rise of SI to a plateau, a lateral mode switched on between two
// stations, and a band pattern that changes once before it is carried downstream unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granrt/continuum/channel/channel_positions.hpp"

using granrt::continuum::channel_positions;

namespace {

const double kW = 1.0;
const int kNx = 48;

// c_bar(x) = 0.5 + a cos(2 pi m x / W) at the cell centres (lateral rms a / sqrt 2).
std::vector<double> mode(int m, double a) {
  std::vector<double> r(kNx);
  for (int i = 0; i < kNx; ++i) r[i] = 0.5 + a * std::cos(2 * std::numbers::pi * m * (i + 0.5) / kNx);
  return r;
}

}  // namespace

TEST(ChannelPositions, KnownCrossingsAndEstablishedBands) {
  std::vector<double> y, si;
  std::vector<std::vector<double>> cbar;
  for (int s = 0; s <= 10; ++s) {
    y.push_back(s);
    si.push_back(s <= 4 ? 0.2 * s : 0.8 - 0.05 * (s - 4));  // plateau 0.8 at y = 4, then lowered
    // Uniform up to y = 4; three bands at y = 5; two bands from y = 6 on (amplitude 0.3: A = 0.212).
    cbar.push_back(s <= 4 ? mode(2, 0.0) : mode(s == 5 ? 3 : 2, 0.3));
  }
  const auto p = channel_positions(y, si, cbar, kW, 0.1);
  EXPECT_DOUBLE_EQ(p.si_plateau, 0.8);
  EXPECT_DOUBLE_EQ(p.si_plateau_y_m, 4.0);
  EXPECT_TRUE(p.si_plateau_reached);
  ASSERT_TRUE(p.segregation_y_m);
  EXPECT_NEAR(*p.segregation_y_m, 2.0, 1e-12);  // SI = 0.4 half-way to the plateau
  ASSERT_TRUE(p.onset_y_m);
  EXPECT_NEAR(*p.onset_y_m, 4.0 + 0.1 / (0.3 / std::sqrt(2.0)), 1e-9);  // A: 0 at y = 4, 0.212 at y = 5
  ASSERT_TRUE(p.bands_y_m);
  EXPECT_DOUBLE_EQ(*p.bands_y_m, 6.0);  // the three bands at y = 5 do not persist
  EXPECT_EQ(p.bands_count, 2);
}

TEST(ChannelPositions, NothingReachedInAShortOrStableChannel) {
  std::vector<double> y = {0, 1, 2, 3}, si = {0.0, 0.1, 0.2, 0.3};
  std::vector<std::vector<double>> cbar(4, mode(2, 0.01));
  const auto p = channel_positions(y, si, cbar, kW, 0.1);
  EXPECT_FALSE(p.si_plateau_reached);  // SI still rises at the outlet
  ASSERT_TRUE(p.segregation_y_m);
  EXPECT_NEAR(*p.segregation_y_m, 1.5, 1e-12);  // a lower bound: half of the largest SI seen
  EXPECT_FALSE(p.onset_y_m);
  EXPECT_FALSE(p.bands_y_m);
  EXPECT_EQ(p.bands_count, 0);
}
