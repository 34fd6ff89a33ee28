// The rolls of a flow labelled in blocks of columns and merged (rolls.hpp, "Blocks of columns") are
// find_rolls's: the same rolls, senses and alternation, their strengths, centres, circulations and
// cell counts to round-off, for every split of the columns into 1 to 4 blocks (the split of a
// distributed run's slabs, and uneven ones down to one column), through the gathered records too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "granrt/diagnostics/roll_block_record.hpp"
#include "granrt/diagnostics/rolls.hpp"
#include "test_support.hpp"

using namespace granrt::diag;

namespace {
constexpr double kPi = std::numbers::pi;
using testsupport::make_grid;

struct Flow {
  Field u, w;
};

// The flow whose computed psi (the column integral of rolls.hpp) is psi_c at the cell centres: the
// cell tops' psi from psi_c = (bottom + top) / 2 upwards, u their difference; w = -dpsi/dx.
Flow flow_of_centre_psi(const Field& psi_c) {
  const Grid& g = psi_c.grid;
  Flow f{Field(g), Field(g)};
  for (int i = 0; i < g.nx; ++i) {
    double below = 0;
    for (int k = 0; k < g.nz; ++k) {
      const double above = 2 * psi_c(i, k) - below;
      f.u(i, k) = (above - below) / g.dz();
      below = above;
    }
  }
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      f.w(i, k) = -(psi_c(periodic_column(i + 1, g.nx), k) - psi_c(periodic_column(i - 1, g.nx), k)) / (2 * g.dx());
  return f;
}

// The flow of psi(x, z) sampled by centred differences (u = dpsi/dz, w = -dpsi/dx).
template <class Psi>
Flow flow_of(const Grid& g, Psi psi) {
  Flow f{Field(g), Field(g)};
  const double h = 1e-7 * g.H;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i), z = g.z(k);
      f.u(i, k) = (psi(x, z + h) - psi(x, z - h)) / (2 * h);
      f.w(i, k) = -(psi(x + h, z) - psi(x - h, z)) / (2 * h);
    }
  return f;
}

// Column counts of the blocks: P blocks as a distributed run splits its slabs (nx / P, one more on
// the first nx % P), and uneven splits with one-column blocks.
std::vector<std::vector<int>> splits(int nx) {
  std::vector<std::vector<int>> s;
  for (int p = 1; p <= 4; ++p) {
    std::vector<int> c;
    for (int r = 0; r < p; ++r) c.push_back(nx / p + (r < nx % p ? 1 : 0));
    s.push_back(c);
  }
  s.push_back({1, nx - 3, 2});
  s.push_back({nx - 1, 1});
  s.push_back({3, 1, nx - 5, 1});
  return s;
}

std::string describe(const std::vector<int>& columns) {
  std::string d = "blocks of";
  for (int c : columns) d += " " + std::to_string(c);
  return d;
}

// Each block labelled on its own, with max|psi| over the blocks.
std::vector<RollBlock> labelled_blocks(const Flow& f, const std::vector<int>& columns, const RollOptions& opt = {}) {
  std::vector<BlockFlow> flows;
  std::vector<StreamfunctionSums> sums;
  double max_abs_psi = 0;
  int first = 0;
  for (int c : columns) {
    flows.push_back(block_of(f.u, f.w, first, c));
    sums.push_back(streamfunction_sums(flows.back()));
    max_abs_psi = std::max(max_abs_psi, sums.back().max_abs_psi);
    first += c;
  }
  std::vector<RollBlock> blocks;
  for (size_t b = 0; b < flows.size(); ++b) blocks.push_back(label_roll_regions(flows[b], sums[b], max_abs_psi, opt));
  return blocks;
}

// Merged rolls of the split equal the serial report: exactly in count, senses, cells and
// alternation; to 1e-12 relative in the values (the order of the sums differs between blocks).
void expect_same_report(const RollReport& serial, const RollReport& merged, const Grid& g, const std::string& what) {
  ASSERT_EQ(merged.count(), serial.count()) << what;
  EXPECT_EQ(merged.alternating, serial.alternating) << what;
  const double tol = 1e-12;
  EXPECT_NEAR(merged.max_strength_m2_s, serial.max_strength_m2_s, tol * serial.max_strength_m2_s) << what;
  EXPECT_NEAR(merged.residual, serial.residual, tol * serial.residual) << what;
  double gamma = 0;
  for (const Roll& r : serial.rolls) gamma = std::max(gamma, std::fabs(r.circulation_m2_s));
  for (int j = 0; j < serial.count(); ++j) {
    const Roll &a = serial.rolls[static_cast<size_t>(j)], &b = merged.rolls[static_cast<size_t>(j)];
    EXPECT_EQ(b.sense, a.sense) << what << " roll " << j;
    EXPECT_EQ(b.cells, a.cells) << what << " roll " << j;
    EXPECT_NEAR(b.strength_m2_s, a.strength_m2_s, tol * std::fabs(a.strength_m2_s)) << what << " roll " << j;
    EXPECT_NEAR(b.x_centre_m, a.x_centre_m, tol * g.W) << what << " roll " << j;
    EXPECT_NEAR(b.z_centre_m, a.z_centre_m, tol * g.H) << what << " roll " << j;
    EXPECT_NEAR(b.circulation_m2_s, a.circulation_m2_s, tol * gamma) << what << " roll " << j;
  }
}

// Every split of `f` gives find_rolls's report, merged directly and through the packed records
// (gathered in rank order); the direct and the packed merges are equal bit for bit.
void expect_every_split_is_serial(const Flow& f, const std::string& name, const RollOptions& opt = {}) {
  const Grid& g = f.u.grid;
  const RollReport serial = find_rolls(f.u, f.w, opt);
  for (const auto& columns : splits(g.nx)) {
    const std::string what = name + ", " + describe(columns);
    const std::vector<RollBlock> blocks = labelled_blocks(f, columns, opt);
    const RollReport merged = merge_rolls(blocks, g.nx, opt);
    expect_same_report(serial, merged, g, what);
    std::vector<double> records;
    for (const auto& b : blocks) {
      const auto r = pack_roll_block(b);
      EXPECT_EQ(r.size(), kRollBlockHeaderValues + 2 * static_cast<size_t>(g.nz) + kRollRegionValues * b.regions.size());
      records.insert(records.end(), r.begin(), r.end());
    }
    const RollReport unpacked = merge_rolls(unpack_roll_blocks(records), g.nx, opt);
    ASSERT_EQ(unpacked.count(), merged.count()) << what;
    for (int j = 0; j < merged.count(); ++j) {
      const Roll &a = merged.rolls[static_cast<size_t>(j)], &b = unpacked.rolls[static_cast<size_t>(j)];
      EXPECT_EQ(a.strength_m2_s, b.strength_m2_s) << what;
      EXPECT_EQ(a.x_centre_m, b.x_centre_m) << what;
      EXPECT_EQ(a.circulation_m2_s, b.circulation_m2_s) << what;
    }
    EXPECT_EQ(unpacked.residual, merged.residual) << what;
  }
}

// The regions of the whole grid as one block (find_rolls's), for what a flow is made of.
RollBlock whole_grid_regions(const Flow& f) {
  const BlockFlow b = block_of(f.u, f.w, 0, f.u.grid.nx);
  const StreamfunctionSums s = streamfunction_sums(b);
  return label_roll_regions(b, s, s.max_abs_psi);
}
}  // namespace

TEST(RollBlocks, OneBlockIsFindRollsBitForBit) {
  const Grid g = make_grid(90, 21, 0.3, 0.02);
  const Flow f = flow_of(g, [&](double x, double z) { return 2e-5 * std::sin(2 * kPi * 3 * (x - 0.113 * g.W) / g.W) * std::sin(kPi * z / g.H); });
  const RollReport a = find_rolls(f.u, f.w);
  const BlockFlow b = block_of(f.u, f.w, 0, g.nx);
  const StreamfunctionSums s = streamfunction_sums(b);
  const RollReport c = merge_rolls({label_roll_regions(b, s, s.max_abs_psi)}, g.nx);
  ASSERT_EQ(a.count(), 6);
  ASSERT_EQ(c.count(), a.count());
  for (int j = 0; j < a.count(); ++j) {
    EXPECT_EQ(c.rolls[static_cast<size_t>(j)].strength_m2_s, a.rolls[static_cast<size_t>(j)].strength_m2_s);
    EXPECT_EQ(c.rolls[static_cast<size_t>(j)].x_centre_m, a.rolls[static_cast<size_t>(j)].x_centre_m);
    EXPECT_EQ(c.rolls[static_cast<size_t>(j)].circulation_m2_s, a.rolls[static_cast<size_t>(j)].circulation_m2_s);
  }
  EXPECT_EQ(c.residual, a.residual);
  EXPECT_EQ(a.residual, streamfunction(f.u, f.w).residual);  // the residual of the streamfunction itself
}

// Six contra-rotating rolls, shifted so that one straddles the periodic wrap x = 0 and others the
// block boundaries.
TEST(RollBlocks, CellularRollsAcrossBlockBoundariesAndTheWrap) {
  const Grid g = make_grid(90, 21, 0.3, 0.02);
  const double x0 = 0.113 * g.W, A = 2e-5;
  const Flow f = flow_of(g, [&](double x, double z) { return A * std::sin(2 * kPi * 3 * (x - x0) / g.W) * std::sin(kPi * z / g.H); });
  const RollReport serial = find_rolls(f.u, f.w);
  ASSERT_EQ(serial.count(), 6);
  EXPECT_TRUE(serial.alternating);
  // A clockwise roll from x0 - W/6 to x0: across x = 0, the first by its centre.
  EXPECT_EQ(serial.rolls.front().sense, -1);
  EXPECT_NEAR(serial.rolls.front().x_centre_m, x0 - g.W / 12, 0.05 * g.dx());
  expect_every_split_is_serial(f, "cellular");
}

// Rolls under a lateral drift: psi = U z + rolls. Near the surface psi > 0 in every column, an
// open-streamline region that is no roll however it is split; the clockwise rolls below it stay.
TEST(RollBlocks, DriftOverRollsIsOpenInEverySplit) {
  const Grid g = make_grid(64, 17, 0.2, 0.02);
  const double A = 2e-5, U = 1.2 * A / g.H;
  const Flow f = flow_of(g, [&](double x, double z) {
    return U * z + A * std::sin(2 * kPi * 2 * (x - 0.37 * g.W) / g.W) * std::sin(kPi * z / g.H);
  });
  const RollBlock regions = whole_grid_regions(f);
  const bool has_open = std::any_of(regions.regions.begin(), regions.regions.end(),
                                    [&](const RegionPart& p) { return p.columns == g.nx; });
  EXPECT_TRUE(has_open);
  const RollReport serial = find_rolls(f.u, f.w);
  ASSERT_EQ(serial.count(), 2);
  for (const Roll& r : serial.rolls) EXPECT_EQ(r.sense, -1);
  EXPECT_FALSE(serial.alternating);
  expect_every_split_is_serial(f, "drift");
}

// A region shaped like ⊐ (two bands joined by a bar at one end, 16 of the 24 columns): in a split
// its bands are two parts of one block each, joined through the block of the bar; they touch the
// same columns, so summing the parts' columns (32 > 24) would call it open. Plus a clockwise roll
// across the wrap and one in the middle; each cell's |psi| is distinct (no ties of the extremum).
TEST(RollBlocks, RegionJoinedThroughAnotherBlockCountsItsColumnsOnce) {
  const Grid g = make_grid(24, 12, 0.24, 0.012);
  Field psi(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double m = 1 + 0.1 * std::sin(0.37 * i + 0.91 * k + 0.2 * i * k);
      const bool band = (i >= 2 && i <= 17) && ((k >= 1 && k <= 3) || (k >= 8 && k <= 10));
      const bool bar = (i >= 16 && i <= 17) && k >= 1 && k <= 10;
      if (band || bar) psi(i, k) = m * (i == 9 && k == 9 ? 1.5 : 1.0);
      else if ((i >= 21 || i <= 1) && k >= 4 && k <= 7) psi(i, k) = -0.6 * m;
      else if (i >= 5 && i <= 12 && k >= 5 && k <= 6) psi(i, k) = -0.8 * m;
    }
  const Flow f = flow_of_centre_psi(psi);
  const RollReport serial = find_rolls(f.u, f.w);
  ASSERT_EQ(serial.count(), 3);
  const Roll& u_shape = *std::find_if(serial.rolls.begin(), serial.rolls.end(), [](const Roll& r) { return r.sense > 0; });
  EXPECT_EQ(u_shape.cells, 2 * 3 * 16 + 2 * 4);
  EXPECT_NEAR(u_shape.x_centre_m, g.x(9), 0.5 * g.dx());
  // Split into blocks of 8: the bands are two parts in each of the first two blocks.
  const std::vector<RollBlock> blocks = labelled_blocks(f, {8, 8, 8});
  int positive_parts = 0;
  for (const auto& p : blocks[0].regions) positive_parts += p.roll.sense > 0;
  EXPECT_EQ(positive_parts, 2);
  expect_every_split_is_serial(f, "joined through another block");
}

// Many small regions of a noisy flow, which cross the block boundaries in every way.
TEST(RollBlocks, NoisyFlowWithManyRegions) {
  const Grid g = make_grid(40, 15, 0.2, 0.02);
  Flow f{Field(g), Field(g)};
  testsupport::GaussianNoise noise(7);
  for (auto& v : f.u.v) v = noise();
  for (auto& v : f.w.v) v = noise();
  const RollBlock regions = whole_grid_regions(f);
  EXPECT_GT(regions.regions.size(), 20u);
  const RollReport serial = find_rolls(f.u, f.w);
  EXPECT_GT(serial.count(), 5);
  expect_every_split_is_serial(f, "noise");
  RollOptions loose;
  loose.neutral_fraction = 0.01;
  loose.min_strength_fraction = 0.02;
  expect_every_split_is_serial(f, "noise, loose thresholds", loose);
}

TEST(RollBlocks, ZeroFlowHasNoRollsInEverySplit) {
  const Grid g = make_grid(32, 16, 1.0, 0.5);
  const Flow f{Field(g), Field(g)};
  for (const auto& columns : splits(g.nx)) {
    const RollReport r = merge_rolls(labelled_blocks(f, columns), g.nx);
    EXPECT_EQ(r.count(), 0);
    EXPECT_FALSE(r.alternating);
    EXPECT_EQ(r.max_strength_m2_s, 0.0);
    EXPECT_EQ(r.residual, 0.0);
  }
}

TEST(RollBlocks, BlocksMustCoverTheGridOnce) {
  const Grid g = make_grid(32, 16, 1.0, 0.5);
  const Flow f = flow_of(g, [&](double x, double z) { return std::sin(2 * kPi * x) * std::sin(kPi * z / g.H); });
  std::vector<RollBlock> blocks = labelled_blocks(f, {10, 10, 12});
  EXPECT_THROW(merge_rolls({blocks[0], blocks[2]}, g.nx), std::invalid_argument);        // a gap
  EXPECT_THROW(merge_rolls({blocks[0], blocks[1], blocks[1], blocks[2]}, g.nx), std::invalid_argument);  // twice
  EXPECT_EQ(merge_rolls({blocks[2], blocks[0], blocks[1]}, g.nx).count(), 2);  // any order
  std::vector<double> record = pack_roll_block(blocks[1]);
  record.pop_back();
  EXPECT_THROW(unpack_roll_blocks(record), std::invalid_argument);
}
