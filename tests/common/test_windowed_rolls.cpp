// Rolls of a time-averaged noisy flow (windowed_rolls.hpp) and the window statistics under them
// (window_mean.hpp): cellular rolls with independent Gaussian noise per snapshot are recovered
// from their window mean, pure noise gives no roll.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "granrt/diagnostics/window_mean.hpp"
#include "granrt/diagnostics/windowed_rolls.hpp"
#include "test_support.hpp"

using namespace granrt::diag;
using testsupport::make_grid;

namespace {

// A DEM-like field grid: 80 x 25 cells of one grain (6 mm) over W = 0.48 m, H = 0.15 m.
Grid dem_grid() { return make_grid(80, 25, 0.48, 0.15); }

// n_snap snapshots 0.5 s apart of cellular rolls (amplitude A, n pairs) plus independent
// Gaussian noise of standard deviation sigma (m/s) on every u and w value.
struct NoisyRun {
  std::vector<double> t;
  std::vector<Field> u, w;
  std::vector<const Field*> up() const { return ptrs(u); }
  std::vector<const Field*> wp() const { return ptrs(w); }
  static std::vector<const Field*> ptrs(const std::vector<Field>& f) {
    std::vector<const Field*> p;
    for (const auto& x : f) p.push_back(&x);
    return p;
  }
};
NoisyRun noisy_run(const Grid& g, double A, int n, double sigma, int n_snap, uint64_t seed) {
  NoisyRun r;
  testsupport::GaussianNoise noise(seed);
  const auto rolls = testsupport::cellular_flow(g, A, n);
  for (int j = 0; j < n_snap; ++j) {
    r.t.push_back(0.5 * j);
    r.u.push_back(rolls.u);
    r.w.push_back(rolls.w);
    for (auto& v : r.u.back().v) v += sigma * noise();
    for (auto& v : r.w.back().v) v += sigma * noise();
  }
  return r;
}

// Noise of the window mean of psi at row k for independent noise sigma per cell: psi at the
// centre of cell k sums k full cells and half of cell k, so var = sigma^2 dz^2 (k + 1/4) per
// snapshot, divided by n for the mean.
double expected_psi_noise(const Grid& g, double sigma, int k, int n) {
  return sigma * g.dz() * std::sqrt((k + 0.25) / n);
}

}  // namespace

TEST(TimeWindow, CentredShiftedAtTheEndsAndEmptyBeyondTheRun) {
  std::vector<double> t;
  for (int j = 0; j <= 40; ++j) t.push_back(0.5 * j);  // 0 .. 20 s
  const TimeWindow mid = select_window(t, 10.0, 5.0);
  EXPECT_EQ(mid.members.size(), 11u);
  EXPECT_DOUBLE_EQ(mid.t_begin_s, 7.5);
  EXPECT_DOUBLE_EQ(mid.t_end_s, 12.5);
  EXPECT_NEAR(mid.mean_time_s, 10.0, 1e-12);
  // The end of the run averages its last 5 s, the start its first 5 s.
  const TimeWindow end = select_window(t, 20.0, 5.0);
  EXPECT_EQ(end.members.size(), 11u);
  EXPECT_DOUBLE_EQ(end.t_begin_s, 15.0);
  EXPECT_NEAR(end.mean_time_s, 17.5, 1e-12);
  const TimeWindow start = select_window(t, 1.0, 5.0);
  EXPECT_EQ(start.members.front(), 0u);
  EXPECT_DOUBLE_EQ(start.t_end_s, 5.0);
  // Within T/2 past the last output the window still holds the run's end; farther out nothing.
  EXPECT_EQ(select_window(t, 22.4, 5.0).members.size(), 11u);
  EXPECT_TRUE(select_window(t, 22.6, 5.0).empty());
  EXPECT_TRUE(select_window(t, -2.6, 5.0).empty());
  // A run shorter than the window: all of it.
  EXPECT_EQ(select_window({3.0, 3.5, 4.0}, 3.2, 5.0).members.size(), 3u);
  // Output times with float round-off (0.1 added 30 times) still fall inside.
  std::vector<double> tf;
  double acc = 0;
  for (int j = 0; j <= 100; ++j, acc += 0.1) tf.push_back(acc);
  EXPECT_EQ(select_window(tf, 5.0, 1.0).members.size(), 11u);
}

TEST(SampleMean, MeanAndStandardErrorOfTheMean) {
  const std::vector<double> a = {1, 10}, b = {2, 10}, c = {3, 10}, d = {6, 10};
  const SampleMean m = sample_mean({&a, &b, &c, &d});
  EXPECT_EQ(m.samples, 4);
  EXPECT_DOUBLE_EQ(m.mean[0], 3.0);
  // s^2 = (4 + 1 + 0 + 9) / 3 = 14/3; se = sqrt(14/3 / 4)
  EXPECT_NEAR(m.standard_error[0], std::sqrt(14.0 / 12.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.standard_error[1], 0.0);
  EXPECT_DOUBLE_EQ(sample_mean({&a}).standard_error[0], 0.0);
}

// Noise of 1e-2 m/s per cell (the order of a DEM cell's grain fluctuations) gives a window
// noise of psi ~6e-5 m^2/s at mid-depth; rolls of 6e-4 m^2/s stand ~10 noise levels above it.
TEST(WindowedRolls, RecoversCellularRollsUnderNoise) {
  const Grid g = dem_grid();
  const double sigma = 0.01, A = 6e-4;  // m/s, m^2/s
  const int n = 2, snaps = 41;          // 4 rolls; 20 s of snapshots
  const NoisyRun run = noisy_run(g, A, n, sigma, snaps, 7);
  const WindowedRollReport r = windowed_rolls(run.t, run.up(), run.wp(), 10.0);
  ASSERT_EQ(r.snapshots, 11);
  ASSERT_TRUE(r.noise_known);
  // The noise estimate is the theoretical one, row by row (pooled over 80 cells x 10 dof: ~3 %).
  for (int k : {0, 5, 12, 24}) {
    const double expect = expected_psi_noise(g, sigma, k, 11);
    EXPECT_NEAR(r.psi_noise_m2_s[static_cast<size_t>(k)], expect, 0.12 * expect) << "row " << k;
  }
  EXPECT_NEAR(r.flow_standard_error_m_s, sigma * std::sqrt(2.0 / 11.0), 0.05 * sigma * std::sqrt(2.0 / 11.0));
  // Four alternating rolls of strength A, each within 4 noise levels (plus 2 % discretisation).
  ASSERT_EQ(r.rolls.count(), 2 * n);
  EXPECT_TRUE(r.rolls.alternating);
  ASSERT_EQ(r.roll_noise_m2_s.size(), r.rolls.rolls.size());
  for (size_t j = 0; j < r.rolls.rolls.size(); ++j) {
    const Roll& roll = r.rolls.rolls[j];
    const double noise = r.roll_noise_m2_s[j];
    EXPECT_NEAR(std::fabs(roll.strength_m2_s), A, 4 * noise + 0.02 * A) << "roll " << j;
    EXPECT_NEAR(noise, expected_psi_noise(g, sigma, static_cast<int>(roll.z_centre_m / g.dz()), 11), 0.15 * noise);
    EXPECT_NEAR(roll.z_centre_m, 0.5 * g.H, 3 * g.dz());
  }
  EXPECT_NEAR(r.rolls.max_strength_m2_s, A, 4 * r.max_strength_noise_m2_s() + 0.02 * A);
  // One snapshot: no scatter, so no noise estimate and nothing counted (the candidates remain).
  const WindowedRollReport one = windowed_rolls({run.t[0]}, {&run.u[0]}, {&run.w[0]}, 0.0);
  EXPECT_FALSE(one.noise_known);
  EXPECT_EQ(one.rolls.count(), 0);
  EXPECT_FALSE(one.candidates.empty());
}

TEST(WindowedRolls, RollsBelowTheNoiseAreNotCounted) {
  const Grid g = dem_grid();
  const double sigma = 0.01;
  const double noise_mid = expected_psi_noise(g, sigma, 12, 11);
  const NoisyRun run = noisy_run(g, 1.0 * noise_mid, 2, sigma, 11, 11);
  const WindowedRollReport r = windowed_rolls(run.t, run.up(), run.wp(), 2.5);
  EXPECT_EQ(r.rolls.count(), 0);
  ASSERT_GE(r.strongest_candidate(), 0);
  const size_t s = static_cast<size_t>(r.strongest_candidate());
  EXPECT_LT(std::fabs(r.candidates[s].strength_m2_s), 5 * r.candidate_noise_m2_s[s]);
}

// Pure noise: no roll in any of 40 seeded windows at the default k = 5. At k = 3 the strongest
// of the many noise extrema of a window passes in about half of them: why the default is 5.
TEST(WindowedRolls, PureNoiseGivesNoRolls) {
  const Grid g = dem_grid();
  int false_k3 = 0, false_k4 = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const NoisyRun run = noisy_run(g, 0.0, 1, 0.01, 11, seed);
    const WindowedRollReport r = windowed_rolls(run.t, run.up(), run.wp(), 2.5);
    ASSERT_TRUE(r.noise_known);
    EXPECT_EQ(r.rolls.count(), 0) << "seed " << seed;
    EXPECT_FALSE(r.candidates.empty());  // the relative thresholds alone see "rolls" in noise
    for (double k : {3.0, 4.0}) {
      WindowedRollOptions o;
      o.window.noise_factor = k;
      if (windowed_rolls(run.t, run.up(), run.wp(), 2.5, o).rolls.count() > 0) ++(k < 3.5 ? false_k3 : false_k4);
    }
  }
  std::printf("pure noise: windows with a false roll out of 40: %d at k = 3, %d at k = 4, 0 at k = 5\n", false_k3,
              false_k4);
  EXPECT_GE(false_k3, 10);
}

TEST(WindowedRolls, NoSnapshotsInTheWindowGiveAnEmptyReport) {
  const Grid g = dem_grid();
  const NoisyRun run = noisy_run(g, 1e-4, 1, 0.0, 5, 3);
  const WindowedRollReport r = windowed_rolls(run.t, run.up(), run.wp(), 30.0);
  EXPECT_EQ(r.snapshots, 0);
  EXPECT_FALSE(r.noise_known);
  EXPECT_TRUE(r.candidates.empty());
  // Noise-free rolls: zero noise, every roll counts.
  const WindowedRollReport clean = windowed_rolls(run.t, run.up(), run.wp(), 1.0);
  EXPECT_EQ(clean.rolls.count(), 2);
  EXPECT_LT(clean.max_strength_noise_m2_s(), 1e-12 * clean.rolls.max_strength_m2_s);  // round-off of the mean
}
