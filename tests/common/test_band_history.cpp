// The band history of a run (band_history.hpp): bands tracked from the onset, raw rows for the
// continuum, window means for particle runs whose c_bar carries grain noise.
//
// The synthetic run: three Gaussian large-rich bands on W = 1 m (wide enough that the large-poor
// gaps between them stand out of the noise too, as in the DEM boxes); two of them approach and merge (their separation falls below the width at which the dip between
// them rises above the row mean), the third stays apart. Their amplitude ramps up linearly over
// the first 10 s, so the onset (lateral rms = threshold) is known. SI(t) is linear.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "granrt/diagnostics/band_history.hpp"
#include "granrt/diagnostics/segregation.hpp"

using namespace granrt::diag;

namespace {

constexpr double kW = 1.0, kSigma = 0.06, kA = 0.2, kDt = 0.5, kTEnd = 60.0;
constexpr int kNx = 100;

double ramp(double t) { return std::min(1.0, t / 10.0); }
// Apart until 14 s, then closing at 0.02 m/s: the pair's gap fills over ~5 s, as in the continuum
// runs' merges (docs/long-time.md).
double separation(double t) { return t < 14.0 ? 0.40 : std::max(0.0, 0.40 - (t - 14.0) * 0.02); }
double si(double t) { return 0.5 - 0.004 * t; }

std::vector<double> row(double t) {
  std::vector<double> c(kNx);
  const double s = separation(t);
  for (int i = 0; i < kNx; ++i) {
    const double x = (i + 0.5) * kW / kNx;
    double v = 0.4;
    for (double xc : {0.25 - 0.5 * s, 0.25 + 0.5 * s, 0.75}) v += ramp(t) * kA * std::exp(-0.5 * std::pow((x - xc) / kSigma, 2));
    c[static_cast<size_t>(i)] = v;
  }
  return c;
}

struct SyntheticBands {
  SpaceTime st{kW};
  std::vector<double> t, si;
};

SyntheticBands make_run(double noise_sigma, unsigned seed = 7) {
  SyntheticBands r;
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int j = 0; j * kDt <= kTEnd + 1e-12; ++j) {
    const double t = j * kDt;
    auto c = row(t);
    for (auto& v : c) v += noise_sigma * n(gen);
    r.st.add(t, c);
    r.t.push_back(t);
    r.si.push_back(si(t));
  }
  return r;
}

// The threshold the noiseless rows reach at t = 5 s (half the ramp).
double threshold() { return lateral_rms(row(5.0)); }

}  // namespace

TEST(BandHistory, RawRowsTrackTheBandsFromTheOnsetAndFindTheOneMerge) {
  const SyntheticBands r = make_run(0.0);
  BandHistoryOptions opt;
  opt.onset_threshold = threshold();
  const BandHistory h = band_history(r.st, r.t, r.si, opt);
  // Tracked from the onset on: the first tracked time is the first row at or above the threshold.
  ASSERT_FALSE(h.tracker.times().empty());
  EXPECT_NEAR(h.tracker.times().front(), 5.0, 1e-12);
  EXPECT_EQ(h.tracker.counts().front(), 3);
  ASSERT_EQ(h.tracker.merges().size(), 1u);
  const MergeEvent& e = h.tracker.merges()[0];
  EXPECT_EQ(e.count_before, 3);
  EXPECT_EQ(e.count_after, 2);
  // The merge is where the dip between the two bumps rises above the row mean: check against
  // the rows themselves (two large-rich bands near x = 0.25 before, one after).
  auto bands_near_quarter = [](double t) {
    int n = 0;
    for (const auto& b : large_rich_bands(row(t), kW))
      if (b.centre_m < 0.5) ++n;
    return n;
  };
  EXPECT_EQ(bands_near_quarter(e.previous_time_s), 2);
  EXPECT_EQ(bands_near_quarter(e.time_s), 1);
  EXPECT_NEAR(e.time_s - e.previous_time_s, kDt, 1e-12);
  ASSERT_TRUE(e.si_before && e.si_after);
  EXPECT_NEAR(*e.si_before, si(e.previous_time_s), 1e-12);
  EXPECT_NEAR(*e.si_after, si(e.time_s), 1e-12);
  EXPECT_EQ(h.final_bands.size(), 2u);
  EXPECT_EQ(h.tracker.births(), 0);
  EXPECT_EQ(h.tracker.deaths(), 0);
  // The tracks: every band at every tracked time, the merged band flagged once, at the merge.
  size_t samples = 0;
  for (int n : h.tracker.counts()) samples += static_cast<size_t>(n);
  ASSERT_EQ(h.tracker.tracks().size(), samples);
  const std::string csv = band_tracks_csv(h);
  EXPECT_EQ(csv.rfind("t_s,id,centre_m,width_m,amplitude,merged\n", 0), 0u);
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), samples + 1);
  size_t flagged = 0;
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);
  while (std::getline(is, line))
    if (line.back() == '1') {
      ++flagged;
      EXPECT_EQ(line.rfind(std::to_string(static_cast<int>(e.time_s)), 0), 0u) << line;
      EXPECT_NE(line.find("," + std::to_string(e.id) + ","), std::string::npos) << line;
    }
  EXPECT_EQ(flagged, 1u);
}

TEST(BandHistory, WindowMeansOfNoisyRowsFindTheMergeOfTheNoiselessRows) {
  const SyntheticBands clean = make_run(0.0);
  BandHistoryOptions raw;
  raw.onset_threshold = threshold();
  const double t_merge = band_history(clean.st, clean.t, clean.si, raw).tracker.merges().at(0).time_s;

  // Grain-like noise: per cell and row 1/20 of the band amplitude (the DEM boxes' fast noise of
  // c_bar is 0.008 per cell and output against band amplitudes of 0.2-0.3, W = 80 d and 120 d).
  const SyntheticBands noisy = make_run(kA / 20.0);
  BandHistoryOptions win = raw;
  win.windowed = true;
  win.window.width_s = 5.0;
  const BandHistory h = band_history(noisy.st, noisy.t, noisy.si, win);
  std::string counts;
  for (size_t k = 0; k < h.tracker.times().size(); ++k)
    counts += " " + std::to_string(h.tracker.times()[k]).substr(0, 5) + ":" + std::to_string(h.tracker.counts()[k]);
  ASSERT_EQ(h.tracker.merges().size(), 1u) << "births " << h.tracker.births() << ", deaths " << h.tracker.deaths()
                                           << "; bands (time: count)" << counts << "; rows merge at " << t_merge;
  const MergeEvent& e = h.tracker.merges()[0];
  EXPECT_EQ(e.count_before, 3);
  EXPECT_EQ(e.count_after, 2);
  std::cerr << "[band history] window means merge at " << e.time_s << " s, noiseless rows at " << t_merge << " s\n";
  // Resolved to the window: the window means straddle the true merge within one window width.
  EXPECT_LE(std::abs(e.time_s - t_merge), win.window.width_s) << "merge at " << e.time_s << " s, rows say " << t_merge;
  EXPECT_NEAR(e.time_s - e.previous_time_s, kDt, 1e-9);  // a window around every row
  // SI at the window times, interpolated in the series (linear here: exact).
  ASSERT_TRUE(e.si_before && e.si_after);
  EXPECT_NEAR(*e.si_before, si(e.previous_time_s), 1e-9);
  EXPECT_NEAR(*e.si_after, si(e.time_s), 1e-9);
  EXPECT_EQ(h.final_bands.size(), 2u);
  EXPECT_EQ(h.tracker.births(), 0);
  EXPECT_EQ(h.tracker.deaths(), 0);
  // The onset, in window means: not before the noiseless rows reach the threshold minus a window.
  ASSERT_FALSE(h.tracker.times().empty());
  EXPECT_GE(h.tracker.times().front(), 5.0 - win.window.width_s);
}

TEST(BandHistory, NothingIsCountedBeforeTheOnsetOrWithoutADiagram) {
  const SyntheticBands r = make_run(0.0);
  BandHistoryOptions opt;
  opt.onset_threshold = 10.0;  // never reached
  for (bool windowed : {false, true}) {
    opt.windowed = windowed;
    const BandHistory h = band_history(r.st, r.t, r.si, opt);
    EXPECT_TRUE(h.tracker.times().empty());
    EXPECT_TRUE(h.final_bands.empty());
    const granrt::Json j = band_history_json(h, opt);
    EXPECT_EQ(j["final_count"].get<int>(), 0);
    EXPECT_EQ(j["merge_count"].get<int>(), 0);
    EXPECT_TRUE(j["final_wavelength_m"].is_null());
    EXPECT_EQ(j["counted_from"].get<std::string>(), windowed ? "windows" : "rows");
  }
  const BandHistory empty = band_history(SpaceTime(kW), {}, {}, opt);
  EXPECT_TRUE(empty.tracker.times().empty());
}

TEST(BandHistory, SummaryRecordHoldsEveryMerge) {
  const SyntheticBands r = make_run(0.0);
  BandHistoryOptions opt;
  opt.onset_threshold = threshold();
  const BandHistory h = band_history(r.st, r.t, r.si, opt);
  const granrt::Json j = band_history_json(h, opt);
  EXPECT_EQ(j["final_count"].get<int>(), 2);
  EXPECT_NEAR(j["final_wavelength_m"].get<double>(), kW / 2, 1e-12);
  ASSERT_EQ(j["merges"].size(), 1u);
  EXPECT_EQ(j["merge_count"].get<int>(), 1);
  EXPECT_NEAR(j["merge_times_s"][0].get<double>(), h.tracker.merges()[0].time_s, 1e-12);
  EXPECT_EQ(j["merges"][0]["count_before"].get<int>(), 3);
  EXPECT_EQ(j["merges"][0]["count_after"].get<int>(), 2);
  EXPECT_NEAR(j["merges"][0]["si_after"].get<double>(), si(h.tracker.merges()[0].time_s), 1e-12);
  EXPECT_TRUE(j["window_width_s"].is_null());
}
