// Diagnostics library on synthetic fields with known answers (model.md §3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include "granrt/case.hpp"
#include "granrt/diagnostics/coarse_grain.hpp"
#include "granrt/diagnostics/field.hpp"
#include "granrt/diagnostics/onset.hpp"
#include "granrt/diagnostics/profiles.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/diagnostics/spectrum.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/version.hpp"
#include "test_support.hpp"

using namespace granrt::diag;
using testsupport::MiniJson;
using testsupport::SyntheticRun;

namespace {
constexpr double kPi = std::numbers::pi;

using testsupport::make_grid;

// c = 1 in the top `n_large` cells (k >= nz - n_large), 0 below; optional partial cell.
Field layered(const Grid& g, int n_large, double partial = -1, int partial_k = -1) {
  Field c(g, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      if (k >= g.nz - n_large) c(i, k) = 1.0;
      if (k == partial_k) c(i, k) = partial;
    }
  return c;
}

double total(const Field& f, double L) {
  double s = 0;
  for (double v : f.v) s += v;
  return s * f.grid.dx() * f.grid.dz() * L;
}
}  // namespace

// ---- grid -------------------------------------------------------------------

TEST(Grid, CellCentresAndIndexing) {
  const Grid g = make_grid(4, 3, 2.0, 0.6);
  EXPECT_DOUBLE_EQ(g.dx(), 0.5);
  EXPECT_DOUBLE_EQ(g.dz(), 0.2);
  EXPECT_DOUBLE_EQ(g.x(0), 0.25);
  EXPECT_DOUBLE_EQ(g.x(3), 1.75);
  EXPECT_DOUBLE_EQ(g.z(2), 0.5);
  EXPECT_EQ(g.size(), 12u);
  EXPECT_EQ(g.index(1, 2), 9u);  // x fastest
  Field f(g, 0.0);
  f(1, 2) = 7;
  EXPECT_EQ(f.v[9], 7);
}

// ---- segregation index ----------------------------------------------------------

TEST(SegregationIndex, PerfectlySegregatedColumnIsOne) {
  // Cell-aligned sharp interface: z_cm,large - z_cm,small = H/2 exactly, for any fraction.
  for (int nz : {2, 8, 10, 33}) {
    const Grid g = make_grid(5, nz, 0.48, 0.12);
    for (int nl : {1, nz / 2, nz - 1}) {
      if (nl < 1 || nl >= nz) continue;
      EXPECT_NEAR(segregation_index(layered(g, nl)), 1.0, 1e-12) << "nz " << nz << " n_large " << nl;
    }
  }
}

TEST(SegregationIndex, HalfFilledInterfaceCellGivesExactDiscreteValue) {
  // nz = 7, c = 1 for k >= 4, c = 1/2 in k = 3, 0 below: by hand,
  // z_l = 18.25/24.5 H, z_s = 6.25/24.5 H -> SI = 2 * 12/24.5 = 48/49.
  const Grid g = make_grid(3, 7, 1.0, 2.5);
  const Field c = layered(g, 3, 0.5, 3);
  EXPECT_NEAR(segregation_index(c), 48.0 / 49.0, 1e-12);
}

TEST(SegregationIndex, MixedIsZeroReversedIsMinusOne) {
  const Grid g = make_grid(6, 12, 0.48, 0.12);
  EXPECT_NEAR(segregation_index(Field(g, 0.5)), 0.0, 1e-12);
  EXPECT_NEAR(segregation_index(Field(g, 0.3)), 0.0, 1e-12);
  Field rev(g, 0.0);
  for (int k = 0; k < g.nz / 2; ++k)
    for (int i = 0; i < g.nx; ++i) rev(i, k) = 1.0;
  EXPECT_NEAR(segregation_index(rev), -1.0, 1e-12);
  // Lateral structure alone (large on the left half, full depth) does not segregate vertically.
  Field side(g, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx / 2; ++i) side(i, k) = 1.0;
  EXPECT_NEAR(segregation_index(side), 0.0, 1e-12);
}

TEST(SegregationIndex, SolidFractionWeightsAndEmptyCells) {
  // Only the lower half holds solids (phi = 0 above, c there is meaningless);
  // inside it large on top: z_l = 3 dz, z_s = 1 dz -> SI = 2 (2 dz) / H = 0.5.
  const Grid g = make_grid(4, 8, 1.0, 1.0);
  Field c(g, 0.7), phi(g, 0.0);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < g.nx; ++i) {
      phi(i, k) = 0.6;
      c(i, k) = k >= 2 ? 1.0 : 0.0;
    }
  EXPECT_NEAR(segregation_index(c, &phi), 0.5, 1e-12);
  // uniform c with non-uniform phi: still zero
  Field cu(g, 0.4), ph2(g, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) ph2(i, k) = 0.1 + 0.05 * k + 0.01 * i;
  EXPECT_NEAR(segregation_index(cu, &ph2), 0.0, 1e-12);
  // one species absent: 0 by convention
  EXPECT_EQ(segregation_index(Field(g, 1.0)), 0.0);
  EXPECT_EQ(segregation_index(Field(g, 0.0)), 0.0);
}

TEST(SegregationIndex, FromParticles) {
  const double H = 0.2;
  const int n = 20;
  std::vector<double> z, vol;
  std::vector<bool> large;
  for (int j = 0; j < n; ++j) {
    z.push_back((j + 0.5) * H / n);
    vol.push_back(j < n / 2 ? 1e-6 : 8e-6);  // larger volumes for the large ones: weights must not matter here
    large.push_back(j >= n / 2);
  }
  EXPECT_NEAR(segregation_index(z, vol, large, H), 1.0, 1e-12);
  std::vector<bool> rev(large.size());
  for (size_t j = 0; j < large.size(); ++j) rev[j] = !large[j];
  EXPECT_NEAR(segregation_index(z, vol, rev, H), -1.0, 1e-12);
  // Mixed: one large and one small at every height.
  std::vector<double> zm, vm;
  std::vector<bool> lm;
  for (int j = 0; j < n; ++j) {
    for (bool l : {false, true}) {
      zm.push_back((j + 0.5) * H / n);
      vm.push_back(l ? 8e-6 : 1e-6);
      lm.push_back(l);
    }
  }
  EXPECT_NEAR(segregation_index(zm, vm, lm, H), 0.0, 1e-12);
  // Volume weighting: small at 0.05 (v=1) and 0.15 (v=3) -> z_s = 0.125; large at 0.1 -> SI = 2(0.1-0.125)/0.2.
  EXPECT_NEAR(segregation_index({0.05, 0.15, 0.1}, {1, 3, 2}, {false, false, true}, 0.2), -0.25, 1e-12);
  EXPECT_THROW(segregation_index({0.1, 0.2}, {1.0}, {true, false}, 1.0), std::invalid_argument);
}

TEST(SegregationIndex, GridAndParticlesAgreeOnTheSameColumn) {
  const Grid g = make_grid(1, 16, 1.0, 0.16);
  Field c(g, 0.0);
  std::vector<double> z, vol;
  std::vector<bool> large;
  for (int k = 0; k < g.nz; ++k) {
    const double ck = 0.5 + 0.4 * std::cos(kPi * (k + 0.5) / g.nz + 2.0);  // smooth, non-trivial profile
    c(0, k) = ck;
    z.push_back(g.z(k));
    vol.push_back(ck);
    large.push_back(true);
    z.push_back(g.z(k));
    vol.push_back(1 - ck);
    large.push_back(false);
  }
  EXPECT_NEAR(segregation_index(c), segregation_index(z, vol, large, g.H), 1e-12);
}

// Per-column SI (the column term of the segregation velocity reads it): each column alone, with
// the same definition as segregation_index. Grid nz = 4, z_k = (k + 1/2) H/4. By hand:
//   column 0: c = 1/2 everywhere                 -> z_l = z_s           -> SI = 0
//   column 1: c = (0, 0, 1, 1) (large on top)    -> z_l = 3H/4, z_s = H/4 -> SI = 2 (H/2) / H = 1
//   column 2: c = (1, 1, 0, 0) (reversed)        -> SI = -1
//   column 3: c = (0, 1/2, 1/2, 1)               -> z_l = (3/16 + 5/16 + 7/8) H / 2 = 11H/16,
//                                                   z_s = (1/8 + 3/16 + 5/16) H / 2 = 5H/16  -> SI = 3/4
TEST(SegregationIndex, ColumnIndexIsTheIndexOfEachColumnAlone) {
  const Grid g = make_grid(4, 4, 0.8, 0.2);
  const double prof[4][4] = {{0.5, 0.5, 0.5, 0.5}, {0, 0, 1, 1}, {1, 1, 0, 0}, {0, 0.5, 0.5, 1}};
  Field c(g), phi(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      c(i, k) = prof[i][k];
      phi(i, k) = 0.5 + 0.03 * k + 0.02 * i;  // varies along z and across the columns
    }
  const std::vector<double> si = column_segregation_index(c);
  ASSERT_EQ(si.size(), 4u);
  EXPECT_NEAR(si[0], 0.0, 1e-12);
  EXPECT_NEAR(si[1], 1.0, 1e-12);
  EXPECT_NEAR(si[2], -1.0, 1e-12);
  EXPECT_NEAR(si[2], -si[1], 1e-12);
  EXPECT_NEAR(si[3], 0.75, 1e-12);
  // The same as segregation_index of a one-column field holding that column (with and without phi).
  const std::vector<double> si_phi = column_segregation_index(c, &phi);
  ASSERT_EQ(si_phi.size(), 4u);
  for (int i = 0; i < g.nx; ++i) {
    const Grid g1 = make_grid(1, g.nz, g.dx(), g.H);
    Field c1(g1), phi1(g1);
    for (int k = 0; k < g.nz; ++k) {
      c1(0, k) = c(i, k);
      phi1(0, k) = phi(i, k);
    }
    EXPECT_NEAR(si[static_cast<size_t>(i)], segregation_index(c1), 1e-12) << "column " << i;
    EXPECT_NEAR(si_phi[static_cast<size_t>(i)], segregation_index(c1, &phi1), 1e-12) << "column " << i;
  }
  // Solid weighting of column 1 by hand: large at k = 2, 3, small at k = 0, 1, weights phi(1, k).
  {
    const double w[4] = {phi(1, 0), phi(1, 1), phi(1, 2), phi(1, 3)};
    const double zl = (w[2] * g.z(2) + w[3] * g.z(3)) / (w[2] + w[3]), zs = (w[0] * g.z(0) + w[1] * g.z(1)) / (w[0] + w[1]);
    EXPECT_NEAR(si_phi[1], 2.0 * (zl - zs) / g.H, 1e-12);
  }
  // Mixed stays 0 whatever the weights; a column of one species only is 0 by convention.
  EXPECT_NEAR(si_phi[0], 0.0, 1e-12);
  Field one(g, 0.5);
  for (int k = 0; k < g.nz; ++k) one(2, k) = 1.0;
  EXPECT_EQ(column_segregation_index(one)[2], 0.0);
}

// Every column the same profile (and the same phi(z)): each column's SI is the global SI.
TEST(SegregationIndex, EqualColumnsEachHaveTheGlobalIndex) {
  const Grid g = make_grid(5, 12, 1.0, 0.3);
  Field c(g), phi(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      c(i, k) = 0.5 + 0.4 * std::tanh((g.z(k) - 0.4 * g.H) / (0.1 * g.H));
      phi(i, k) = 0.62 - 0.01 * k;
    }
  const double global = segregation_index(c), global_phi = segregation_index(c, &phi);
  EXPECT_GT(global, 0.3);  // a non-trivial, partly segregated profile
  EXPECT_NE(global, global_phi);
  const auto si = column_segregation_index(c), si_phi = column_segregation_index(c, &phi);
  ASSERT_EQ(si.size(), 5u);
  ASSERT_EQ(si_phi.size(), 5u);
  for (size_t i = 0; i < si.size(); ++i) {
    EXPECT_NEAR(si[i], global, 1e-12) << i;
    EXPECT_NEAR(si_phi[i], global_phi, 1e-12) << i;
  }
}

// ---- depth average and lateral rms ----------------------------------------------

TEST(DepthAverage, PlainAndSolidWeighted) {
  const Grid g = make_grid(3, 2, 3.0, 1.0);
  Field c(g), phi(g);
  for (int i = 0; i < 3; ++i) {
    c(i, 0) = 0.1 * i;
    c(i, 1) = 0.3 * i;
    phi(i, 0) = 1.0;
    phi(i, 1) = 3.0;
  }
  const auto plain = depth_average(c);
  const auto w = depth_average(c, &phi);
  ASSERT_EQ(plain.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(plain[i], 0.2 * i, 1e-15);
    EXPECT_NEAR(w[i], (0.1 * i + 0.9 * i) / 4.0, 1e-15);
  }
  Field zero(g, 0.0);
  EXPECT_EQ(depth_average(c, &zero), std::vector<double>(3, 0.0));  // no solid: 0, not NaN
  const auto h = horizontal_average(c);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(h[0], 0.1, 1e-15);
  EXPECT_NEAR(h[1], 0.3, 1e-15);
}

TEST(LateralRms, SinusoidHasAmplitudeOverSqrt2) {
  for (int m : {1, 3, 7, 20}) {
    const Grid g = make_grid(64, 4, 2.5, 0.3);
    const double A = 0.37;
    std::vector<double> cb(64);
    for (int i = 0; i < 64; ++i) cb[i] = 0.45 + A * std::cos(2 * kPi * m * g.x(i) / g.W + 0.3);
    EXPECT_NEAR(lateral_rms(cb), A / std::sqrt(2.0), 1e-12) << "m = " << m;
  }
  EXPECT_EQ(lateral_rms({}), 0.0);
  EXPECT_EQ(lateral_rms({0.3, 0.3, 0.3}), 0.0);
}

TEST(LateralRms, ZeroForAnyPurelyVerticalStructure) {
  const Grid g = make_grid(40, 10, 1.0, 1.0);
  Field c(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) c(i, k) = 0.5 + 0.5 * std::tanh((g.z(k) - 0.37) / 0.05);
  EXPECT_NEAR(lateral_rms(depth_average(c)), 0.0, 1e-15);
  EXPECT_GT(segregation_index(c), 0.5);
}

// ---- spectrum ---------------------------------------------------------------------

TEST(Spectrum, DominantModeRecoversModeWavelengthAndAmplitude) {
  const int n = 128;
  const double W = 0.48, A = 0.2;
  for (int m : {1, 2, 5, 13, 40, 63}) {
    std::vector<double> s(n);
    for (int i = 0; i < n; ++i) s[i] = A * std::cos(2 * kPi * m * (i + 0.5) / n);
    const auto d = dominant_mode(s, W);
    EXPECT_EQ(d.mode, m);
    EXPECT_DOUBLE_EQ(d.wavelength, W / m);
    EXPECT_NEAR(d.amplitude, A, 1e-12) << "m = " << m;
  }
}

TEST(Spectrum, WithMeanOffsetPhaseAndNoise) {
  const int n = 100;
  const double W = 1.7, A = 0.15;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> noise(-0.005, 0.005);
  for (int m : {1, 4, 9, 25}) {
    std::vector<double> s(n);
    for (int i = 0; i < n; ++i) s[i] = 0.5 + A * std::sin(2 * kPi * m * (i + 0.5) / n + 1.1) + noise(rng);
    const auto d = dominant_mode(s, W);
    EXPECT_EQ(d.mode, m);
    EXPECT_DOUBLE_EQ(d.wavelength, W / m);
    EXPECT_NEAR(d.amplitude, A, 3e-3) << "m = " << m;
    const auto amp = mode_amplitudes(s);
    ASSERT_EQ(amp.size(), static_cast<size_t>(n / 2 + 1));
    EXPECT_NEAR(amp[0], 0.5, 2e-3);  // mean
  }
}

TEST(Spectrum, TwoModesAndNyquist) {
  const int n = 64;
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i)
    s[i] = 0.2 * std::cos(2 * kPi * 3 * i / n) + 0.1 * std::cos(2 * kPi * 7 * i / n + 0.4);
  const auto d = dominant_mode(s, 1.0);
  EXPECT_EQ(d.mode, 3);
  const auto amp = mode_amplitudes(s);
  EXPECT_NEAR(amp[3], 0.2, 1e-12);
  EXPECT_NEAR(amp[7], 0.1, 1e-12);
  EXPECT_NEAR(amp[5], 0.0, 1e-12);

  std::vector<double> ny(n);
  for (int i = 0; i < n; ++i) ny[i] = (i % 2 ? -0.3 : 0.3);
  const auto dn = dominant_mode(ny, 2.0);
  EXPECT_EQ(dn.mode, n / 2);
  EXPECT_DOUBLE_EQ(dn.wavelength, 2.0 / (n / 2));
  EXPECT_NEAR(dn.amplitude, 0.3, 1e-12);
}

TEST(Spectrum, ConstantSignalHasModeZero) {
  // spectrum.hpp: "mode = 0: signal is constant". The DFT of a constant leaves
  // round-off (~1e-17) in the modes m >= 1, which must not count as a mode.
  EXPECT_EQ(dominant_mode(std::vector<double>(64, 0.0), 1.0).mode, 0);
  for (double level : {0.42, 1.0, 0.5}) {
    const auto c = dominant_mode(std::vector<double>(64, level), 1.0);
    EXPECT_EQ(c.mode, 0) << "constant " << level << ": amplitude " << c.amplitude;
    EXPECT_EQ(c.wavelength, 0.0) << "constant " << level;
  }
}

// ---- onset and tail means ------------------------------------------------------------

TEST(Onset, LinearInterpolationBetweenSamples) {
  // A = 0.03 (t - 4) for t >= 4 crosses 0.1 at t = 22/3, between samples 7.25 and 7.5.
  std::vector<double> t, A;
  for (int j = 0; j <= 40; ++j) {
    t.push_back(0.25 * j);
    A.push_back(SyntheticRun::A(0.25 * j));
  }
  const auto o = detect_onset(t, A, 0.1);
  ASSERT_TRUE(o.has_value());
  EXPECT_NEAR(o->time, 22.0 / 3.0, 1e-12);
  EXPECT_EQ(o->index, 30u);  // t = 7.5
  // A different threshold moves the crossing: 0.06 at t = 6 exactly (a sample).
  const auto o2 = detect_onset(t, A, 0.06);
  ASSERT_TRUE(o2.has_value());
  EXPECT_NEAR(o2->time, 6.0, 1e-12);
  // Above threshold from the first sample: onset at t[0].
  const auto o3 = detect_onset({1.0, 2.0}, {0.5, 0.6}, 0.1);
  ASSERT_TRUE(o3.has_value());
  EXPECT_EQ(o3->time, 1.0);
  EXPECT_EQ(o3->index, 0u);
}

TEST(Onset, NoneWhenBelowThresholdAndFirstCrossingOnly) {
  EXPECT_FALSE(detect_onset({0, 1, 2, 3}, {0.0, 0.05, 0.099, 0.02}, 0.1).has_value());
  EXPECT_FALSE(detect_onset({}, {}, 0.1).has_value());
  // crosses, falls, crosses again: the first crossing counts
  const auto o = detect_onset({0, 1, 2, 3, 4}, {0.0, 0.2, 0.0, 0.0, 0.4}, 0.1);
  ASSERT_TRUE(o.has_value());
  EXPECT_NEAR(o->time, 0.5, 1e-12);
  EXPECT_THROW(detect_onset({0, 1}, {0.0}, 0.1), std::invalid_argument);
}

TEST(TailMean, LastFractionOfTheTimeSpan) {
  std::vector<double> t, y;
  for (int j = 0; j <= 10; ++j) {
    t.push_back(j);
    y.push_back(j);
  }
  EXPECT_NEAR(tail_mean(t, y, 0.1), 9.5, 1e-12);   // t >= 9
  EXPECT_NEAR(tail_mean(t, y, 0.5), 7.5, 1e-12);   // t >= 5
  EXPECT_NEAR(tail_mean(t, y, 1.0), 5.0, 1e-12);   // everything
  EXPECT_NEAR(tail_mean(t, y, 1e-6), 10.0, 1e-12); // at least the last sample
  // Non-uniform sampling: t >= 9 keeps 9.5 and 10.
  EXPECT_NEAR(tail_mean({0, 1, 9.5, 10}, {100, 100, 1, 3}, 0.1), 2.0, 1e-12);
  // Offset start time: span [20, 30], last 10% -> t >= 29.
  EXPECT_NEAR(tail_mean({20, 25, 28.9, 29, 30}, {0, 0, 0, 4, 6}, 0.1), 5.0, 1e-12);
  EXPECT_THROW(tail_mean({}, {}, 0.1), std::invalid_argument);
}

// ---- coarse graining -------------------------------------------------------------------

TEST(CoarseGrain, ConservesTotalWeightToRoundOff) {
  const Grid g = make_grid(16, 8, 0.48, 0.12);
  const double L = 0.06;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0, g.W), uz(0, g.H), uw(1e-9, 5e-7);
  for (double sigma : {0.003, 0.006, 0.03, 0.3}) {
    std::vector<ParticleSample> ps;
    double sum = 0;
    for (int p = 0; p < 500; ++p) {
      ps.push_back({ux(rng), uz(rng), uw(rng)});
      sum += ps.back().weight;
    }
    const Field f = coarse_grain(g, ps, sigma, L);
    EXPECT_NEAR(total(f, L) / sum, 1.0, 1e-12) << "sigma " << sigma;
    for (double v : f.v) EXPECT_GE(v, 0.0);
  }
}

TEST(CoarseGrain, ConservesNearPeriodicAndMirrorBoundaries) {
  const Grid g = make_grid(12, 6, 0.48, 0.12);
  const double L = 0.05, sigma = 0.006, w = 3e-7;
  const double eps = 1e-12;
  const std::vector<std::pair<double, double>> positions = {
      {0.0, 0.06},          {g.W, 0.06},      {g.W - eps, 0.06}, {-0.01, 0.06}, {g.W + 0.013, 0.06},
      {0.2, 0.0},           {0.2, g.H},       {0.2, 1e-4},       {0.2, g.H - 1e-4},
      {0.0, 0.0},           {g.W - eps, g.H}, {0.2, -0.002},     {0.2, g.H + 0.002}};
  for (const auto& [x, z] : positions) {
    const Field f = coarse_grain(g, {{x, z, w}}, sigma, L);
    EXPECT_NEAR(total(f, L) / w, 1.0, 1e-12) << "particle at x = " << x << ", z = " << z;
  }
  // A particle exactly at x = 0 spreads symmetrically over cells 0 and nx-1 (periodic).
  const Field f0 = coarse_grain(g, {{0.0, 0.06, w}}, sigma, L);
  const double peak = *std::max_element(f0.v.begin(), f0.v.end());
  for (int k = 0; k < g.nz; ++k) {
    EXPECT_NEAR(f0(0, k), f0(g.nx - 1, k), 1e-12 * peak);
    EXPECT_NEAR(f0(1, k), f0(g.nx - 2, k), 1e-12 * peak);
  }
  EXPECT_GT(f0(0, 2), 0.0);
  // Shifting by W changes nothing.
  const Field fa = coarse_grain(g, {{0.1, 0.05, w}}, sigma, L);
  const Field fb = coarse_grain(g, {{0.1 + g.W, 0.05, w}}, sigma, L);
  for (size_t j = 0; j < fa.v.size(); ++j) EXPECT_NEAR(fa.v[j], fb.v[j], 1e-9 * fa.v[j] + 1e-300);
  // A particle at the bed (z = 0): mirror folding keeps all of its weight in the bottom rows,
  // the bottom cell receiving the most.
  const Field fz = coarse_grain(g, {{0.2, 0.0, w}}, sigma, L);
  const int ic = static_cast<int>(0.2 / g.dx());
  EXPECT_GT(fz(ic, 0), fz(ic, 1));
  EXPECT_GT(fz(ic, 1), fz(ic, 2));
}

TEST(CoarseGrain, UniformCloudGivesNearlyUniformField) {
  const Grid g = make_grid(16, 8, 0.48, 0.12);
  const double L = 0.06, sigma = 0.01;
  const int n = 200000;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0, g.W), uz(0, g.H);
  const double vol = 1e-7;
  std::vector<ParticleSample> ps;
  ps.reserve(n);
  for (int p = 0; p < n; ++p) ps.push_back({ux(rng), uz(rng), vol});
  const Field f = coarse_grain(g, ps, sigma, L);
  const double expected = n * vol / (g.W * g.H * L);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) EXPECT_NEAR(f(i, k) / expected, 1.0, 0.1) << "cell " << i << ", " << k;
  // Rows next to the walls are not depleted (mirror), to within sampling noise (~1%).
  const auto prof = horizontal_average(f);
  for (int k = 0; k < g.nz; ++k) EXPECT_NEAR(prof[k] / expected, 1.0, 0.03) << "row " << k;
  EXPECT_NEAR(total(f, L) / (n * vol), 1.0, 1e-12);
}

TEST(CoarseGrain, PhasesGiveConcentrationAndSolidFraction) {
  const Grid g = make_grid(8, 4, 0.8, 0.4);
  const double L = 0.1, sigma = 0.01;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0, g.W), uz(0, g.H);
  std::vector<double> x, z, vol;
  std::vector<bool> large;
  const int n = 20000;
  for (int p = 0; p < n; ++p) {
    x.push_back(ux(rng));
    z.push_back(uz(rng));
    vol.push_back(1e-6);
    large.push_back(x.back() < g.W / 2);  // large on the left half only
  }
  const auto ph = coarse_grain_phases(g, x, z, vol, large, sigma, L);
  const double phi_expected = n * 1e-6 / (g.W * g.H * L);  // 0.625
  for (int k = 0; k < g.nz; ++k) {
    for (int i : {1, 2}) EXPECT_GT(ph.c(i, k), 1.0 - 1e-9) << i << "," << k;  // > 4 sigma from x = 0 and W/2
    for (int i : {5, 6}) EXPECT_LT(ph.c(i, k), 1e-9) << i << "," << k;
    for (int i = 0; i < g.nx; ++i) EXPECT_NEAR(ph.phi(i, k) / phi_expected, 1.0, 0.15);
  }
  // Only large particles: c = 1 wherever there are solids.
  std::vector<bool> all_large(x.size(), true);
  const auto pl = coarse_grain_phases(g, x, z, vol, all_large, sigma, L);
  for (double c : pl.c.v) EXPECT_NEAR(c, 1.0, 1e-12);
  // Solids only in the lower half: c = 0 (not NaN) in the empty cells above.
  std::vector<double> zl;
  for (double zz : z) zl.push_back(zz * 0.4);  // z in [0, 0.16): cells k = 0, 1
  const auto pe = coarse_grain_phases(g, x, zl, vol, all_large, 0.005, L);
  for (int i = 0; i < g.nx; ++i) {
    EXPECT_NEAR(pe.c(i, 0), 1.0, 1e-12);
    EXPECT_EQ(pe.c(i, 3), 0.0);
    EXPECT_LT(pe.phi(i, 3), 1e-3);
  }
}

// ---- profiles -----------------------------------------------------------------------------

TEST(Profiles, ReducedDensity) {
  const Grid g = make_grid(2, 2, 1, 1);
  Field c(g), phi(g);
  c.v = {0.0, 1.0, 0.5, 0.25};
  phi.v = {0.6, 0.6, 0.6, 0.0};
  const Field r = reduced_density(c, phi, 1.5);
  EXPECT_NEAR(r.v[0], 0.6, 1e-15);
  EXPECT_NEAR(r.v[1], 0.9, 1e-15);
  EXPECT_NEAR(r.v[2], 0.75, 1e-15);
  EXPECT_EQ(r.v[3], 0.0);
}

TEST(Profiles, TransverseStats) {
  const Grid g = make_grid(5, 2, 1, 1);
  Field u(g, 0.0), w(g, 0.0);
  u(2, 1) = 3.0;
  w(2, 1) = -4.0;
  auto s = transverse_stats(u, w);
  EXPECT_DOUBLE_EQ(s.max_speed, 5.0);
  EXPECT_NEAR(s.vrms, std::sqrt(25.0 / 10.0), 1e-15);
  // Rigid rotation-like field: u = A sin, w = A cos -> speed A everywhere.
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      u(i, k) = 0.2 * std::sin(0.7 * i + k);
      w(i, k) = 0.2 * std::cos(0.7 * i + k);
    }
  s = transverse_stats(u, w);
  EXPECT_NEAR(s.vrms, 0.2, 1e-15);
  EXPECT_NEAR(s.max_speed, 0.2, 1e-15);
  const auto z = transverse_stats(Field(g, 0.0), Field(g, 0.0));
  EXPECT_EQ(z.vrms, 0.0);
  EXPECT_EQ(z.max_speed, 0.0);
}

// ---- space-time ----------------------------------------------------------------------------

TEST(SpaceTime, FlatLayoutIsRowMajorTimeByX) {
  SpaceTime st(0.48);
  EXPECT_EQ(st.nx(), 0u);
  EXPECT_TRUE(st.flat().empty());
  for (int r = 0; r < 3; ++r) st.add(0.5 * r, {10.0 * r + 0, 10.0 * r + 1, 10.0 * r + 2, 10.0 * r + 3});
  EXPECT_EQ(st.nx(), 4u);
  EXPECT_DOUBLE_EQ(st.W(), 0.48);
  EXPECT_EQ(st.times(), (std::vector<double>{0.0, 0.5, 1.0}));
  const auto f = st.flat();
  ASSERT_EQ(f.size(), 12u);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 4; ++i) EXPECT_EQ(f[static_cast<size_t>(r * 4 + i)], 10.0 * r + i);
  EXPECT_THROW(st.add(2.0, {1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(st.rows().size(), 3u);  // the bad row was not added
}

// ---- summary ---------------------------------------------------------------------------------

TEST(Summary, SyntheticSeriesKnownAnswers) {
  granrt::Case c;  // defaults: H = 20 d = 0.12 m, W = 80 d = 0.48 m, threshold 0.1, final window 10 %
  c.name = "synthetic";
  const Grid g = SyntheticRun::grid(c, 64, 8);
  ASSERT_NEAR(g.W, 0.48, 1e-15);
  ASSERT_NEAR(g.H, 0.12, 1e-15);
  const auto ts = SyntheticRun::series();
  const auto st = SyntheticRun::spacetime(g);
  // The space-time rows carry the lateral rms of the series.
  for (size_t r = 0; r < st.rows().size(); ++r)
    ASSERT_NEAR(lateral_rms(st.rows()[r]), ts.row(r)[2], 1e-12) << "row " << r;

  SummaryInputs in;
  in.solver = "continuum";
  in.the_case = &c;
  in.series = &ts;
  in.spacetime = &st;
  in.wall_time_s = 12.5;
  const granrt::Json j = build_summary(in);
  const MiniJson s = MiniJson::parse(j.dump());
  EXPECT_EQ(s.at("solver").str, "continuum");
  EXPECT_EQ(s.at("case").str, "synthetic");
  EXPECT_EQ(s.at("granrt_version").str, std::string(granrt::kVersionString));
  EXPECT_NE(s.at("granrt_version").str.find('+'), std::string::npos);  // version + git hash
  EXPECT_EQ(s.at("seed").num, 1);
  EXPECT_NEAR(s.at("t_end_s").num, 10.0, 1e-12);
  EXPECT_NEAR(s.at("si.initial").num, 0.0, 1e-12);
  EXPECT_NEAR(s.at("si.max").num, SyntheticRun::kSiMax, 1e-9);
  EXPECT_NEAR(s.at("si.t_max_s").num, SyntheticRun::kSiTMax, 1e-12);
  EXPECT_NEAR(s.at("si.final").num, SyntheticRun::kSiFinal, 1e-9);
  ASSERT_EQ(s.at("unstable").kind, MiniJson::Bool);
  EXPECT_TRUE(s.at("unstable").b);
  ASSERT_EQ(s.at("onset_time_s").kind, MiniJson::Number);
  EXPECT_NEAR(s.at("onset_time_s").num, SyntheticRun::kOnset, 1e-8);
  ASSERT_EQ(s.at("wavelength_over_H").kind, MiniJson::Number);
  EXPECT_NEAR(s.at("wavelength_over_H").num, SyntheticRun::kWavelengthOnset, 1e-9);
  ASSERT_EQ(s.at("final_wavelength_over_H").kind, MiniJson::Number);
  EXPECT_NEAR(s.at("final_wavelength_over_H").num, SyntheticRun::kWavelengthFinal, 1e-9);
  EXPECT_NEAR(s.at("mean_downslope_speed_m_s").num, SyntheticRun::kVFinal, 1e-9);
  EXPECT_NEAR(s.at("max_transverse_speed_over_mean_downslope").num, SyntheticRun::kRatioFinal, 1e-9);
  EXPECT_NEAR(s.at("wall_time_s").num, 12.5, 1e-12);
  EXPECT_TRUE(s.has("case_hash"));
  EXPECT_NO_THROW(granrt::check_finite(j));
}

TEST(Summary, ThresholdAndWindowComeFromTheCase) {
  granrt::Case c;
  c.set("diagnostics.onset_threshold", 0.06);  // crossing at t = 6 exactly (a sample)
  c.set("diagnostics.final_window", 0.5);      // t in [5, 10]
  const Grid g = SyntheticRun::grid(c, 64, 8);
  const auto ts = SyntheticRun::series();
  const auto st = SyntheticRun::spacetime(g);
  SummaryInputs in;
  in.solver = "dem";
  in.the_case = &c;
  in.series = &ts;
  in.spacetime = &st;
  const MiniJson s = MiniJson::parse(build_summary(in).dump());
  EXPECT_NEAR(s.at("onset_time_s").num, 6.0, 1e-9);
  // si over t = 5, 5.25, ..., 10: 0.9 - 0.02 * mean(t - 5) = 0.9 - 0.02 * 2.5
  EXPECT_NEAR(s.at("si.final").num, 0.85, 1e-9);
  EXPECT_NEAR(s.at("mean_downslope_speed_m_s").num, 0.4 + 0.01 * 7.5, 1e-9);
}

TEST(Summary, StableRunHasNullOnsetAndWavelengths) {
  granrt::Case c;
  const Grid g = SyntheticRun::grid(c, 32, 4);
  granrt::TimeSeries ts({"t", "si", "lateral_rms", "max_transverse_speed"});
  SpaceTime st(g.W);
  for (int j = 0; j <= 20; ++j) {
    const double t = 0.5 * j;
    ts.add_row({t, 0.1 * t / 10, 0.01, 0.001});
    std::vector<double> row(static_cast<size_t>(g.nx));
    for (int i = 0; i < g.nx; ++i) row[i] = 0.5 + 0.01 * std::sqrt(2.0) * std::cos(2 * kPi * 3 * g.x(i) / g.W);
    st.add(t, row);
  }
  SummaryInputs in;
  in.solver = "continuum";
  in.the_case = &c;
  in.series = &ts;
  in.spacetime = &st;
  const MiniJson s = MiniJson::parse(build_summary(in).dump());
  EXPECT_FALSE(s.at("unstable").b);
  EXPECT_TRUE(s.at("onset_time_s").is_null());
  EXPECT_TRUE(s.at("wavelength_over_H").is_null());
  EXPECT_TRUE(s.at("final_wavelength_over_H").is_null());
  // no mean_downslope_speed column -> null speed and ratio
  EXPECT_TRUE(s.at("mean_downslope_speed_m_s").is_null());
  EXPECT_TRUE(s.at("max_transverse_speed_over_mean_downslope").is_null());
  EXPECT_NEAR(s.at("si.final").num, 0.1 * 9.5 / 10, 1e-9);  // t = 9, 9.5, 10
}

TEST(Summary, EmptySeries) {
  granrt::Case c;
  granrt::TimeSeries ts(SyntheticRun::columns());
  SummaryInputs in;
  in.solver = "dem";
  in.the_case = &c;
  in.series = &ts;
  const MiniJson s = MiniJson::parse(build_summary(in).dump());
  EXPECT_TRUE(s.at("t_end_s").is_null());
  EXPECT_EQ(s.at("solver").str, "dem");
}
