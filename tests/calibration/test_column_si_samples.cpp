// The column's SI carried by the layer segregation samples (dem_run_samples.cpp; the column term of
// the segregation law, segregation_fit.hpp): each sample of output interval (t_k - dt, t_k] gets
// the run's SI of timeseries.csv at the interval's middle t_k - dt/2, linearly interpolated between
// the series' rows; NaN where the series does not reach.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "granrt/calibration/dem_run_samples.hpp"
#include "synthetic_dem_run.hpp"

using namespace granrt::calibration;
using granrt::calibration::testing::SyntheticRunSpec;
using granrt::calibration::testing::SyntheticTruth;
using granrt::calibration::testing::write_synthetic_run;
namespace fs = std::filesystem;

namespace {

// A segregating mixture, steady in speed, outputs every 0.25 s up to 10 s.
DemRunData synthetic_mixture(const fs::path& dir) {
  SyntheticRunSpec s;
  s.overrides = {"geometry.H=10", "geometry.W=10", "geometry.L=8", "run.output_interval=0.25",
                 "geometry.theta_deg=25", "material.density_ratio=2", "initial.large_fraction=0.5"};
  s.c_slope = 0.8;
  write_synthetic_run(dir.string(), s, SyntheticTruth{});
  return load_dem_run(dir.string());
}

// The run's time series resampled every `step` s from t0 to t1, SI = a + b t (exact under linear
// interpolation), the other columns kept at their mean.
granrt::TimeSeries with_si(const granrt::TimeSeries& ts, double t0, double t1, double step, double a, double b) {
  granrt::TimeSeries out(ts.columns());
  std::vector<double> mean(ts.columns().size(), 0.0);
  for (size_t r = 0; r < ts.rows(); ++r)
    for (size_t q = 0; q < mean.size(); ++q) mean[q] += ts.row(r)[q] / static_cast<double>(ts.rows());
  for (int i = 0; t0 + i * step <= t1 + 1e-12; ++i) {
    std::vector<double> row = mean;
    for (size_t q = 0; q < row.size(); ++q) {
      if (ts.columns()[q] == "t") row[q] = t0 + i * step;
      if (ts.columns()[q] == "si") row[q] = a + b * (t0 + i * step);
    }
    out.add_row(row);
  }
  return out;
}

// The output index k of a sample, from its origin "... layer j output k".
int output_of(const SegregationSample& a) {
  const size_t p = a.origin.rfind(" output ");
  return p == std::string::npos ? -1 : std::stoi(a.origin.substr(p + 8));
}

}  // namespace

TEST(ColumnSiSamples, LayerSamplesCarryTheRunsSiAtTheIntervalMiddle) {
  const fs::path root = fs::temp_directory_path() / ("granrt_column_si_" + std::to_string(::getpid()));
  fs::remove_all(root);
  DemRunData run = synthetic_mixture(root / "mix");
  const double dt = 0.25, a = 0.05, b = 0.08;  // SI from 0.05 to 0.85 over the run
  // Rows every 0.1 s: the interval middles (0.125, 0.375, ...) fall between rows.
  run.series = with_si(run.series, 0.0, 10.0, 0.1, a, b);
  const RunSamples rs = extract_samples(run, 0.0);
  ASSERT_FALSE(rs.segregation.empty());
  size_t checked = 0;
  for (const auto& s : rs.segregation) {
    const int k = output_of(s);
    ASSERT_GE(k, 1) << s.origin;
    const double t_mid = k * dt - 0.5 * dt;
    ASSERT_TRUE(std::isfinite(s.column_si)) << s.origin;
    EXPECT_NEAR(s.column_si, a + b * t_mid, 1e-12) << s.origin;
    ++checked;
  }
  EXPECT_GT(checked, 20u);
  // A series starting at 3 s (the steady window, the second half, still covered): the intervals
  // whose middle lies before it carry no SI (NaN), the others still the interpolated value.
  run.series = with_si(run.series, 3.0, 10.0, 0.1, a, b);
  const RunSamples short_rs = extract_samples(run, 0.0);
  size_t nan = 0, finite = 0;
  for (const auto& s : short_rs.segregation) {
    const double t_mid = output_of(s) * dt - 0.5 * dt;
    if (t_mid < 3.0 - 1e-9) {
      EXPECT_TRUE(std::isnan(s.column_si)) << s.origin << ": " << s.column_si;
      ++nan;
    } else {
      EXPECT_NEAR(s.column_si, a + b * t_mid, 1e-12) << s.origin;
      ++finite;
    }
  }
  EXPECT_GT(nan, 0u);
  EXPECT_GT(finite, 0u);
  fs::remove_all(root);
}

// The wall term's coordinate (segregation_fit.hpp): each layer sample of output interval
// (t_k - dt, t_k] carries the height of its layer above the base at the interval's start, the flow
// depth times the fraction of the bed's solid volume below the layer's centre (the solid-volume
// coordinate of diagnostics/solid_volume_map.hpp), written here from its definition.
TEST(ColumnSiSamples, LayerSamplesCarryTheirSolidVolumeHeightAboveTheBase) {
  const fs::path root = fs::temp_directory_path() / ("granrt_height_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const DemRunData run = synthetic_mixture(root / "mix");
  const RunSamples rs = extract_samples(run, 0.0);
  ASSERT_FALSE(rs.segregation.empty());
  const double H = run.the_case.length_m("geometry.H");
  const granrt::calibration::LayerHistory& L = run.layers;
  size_t checked = 0;
  for (const auto& s : rs.segregation) {
    const int k = output_of(s);
    const size_t p = s.origin.rfind(" layer ");
    ASSERT_NE(p, std::string::npos) << s.origin;
    const size_t j = static_cast<size_t>(std::stoi(s.origin.substr(p + 7)));
    double below = 0, total = 0;
    for (size_t i = 0; i < L.n_layers; ++i) {
      const double phi = L.at("all/phi", static_cast<size_t>(k - 1), i);
      if (i < j) below += phi;
      if (i == j) below += 0.5 * phi;
      total += phi;
    }
    ASSERT_GT(total, 0.0);
    EXPECT_NEAR(s.height_above_base, H * below / total, 1e-12 * H) << s.origin;
    EXPECT_GT(s.height_above_base, 0.0);
    EXPECT_LT(s.height_above_base, H);
    ++checked;
  }
  EXPECT_GT(checked, 20u);
  fs::remove_all(root);
}
