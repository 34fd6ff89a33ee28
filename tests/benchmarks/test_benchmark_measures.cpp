// The measures of the benchmark driver (driver/run_measures.hpp) and the references they are
// compared with (driver/reference_value.hpp), each on a synthetic input with a known answer:
//   series: the first v_rms maximum (time and value; a later, higher one is not it; none gives
//     NaN), the SI plateau (mean of the last 20 % of the samples), the SI half time;
//   run directory: the interface growth rate (a sharp interface z_i = H/2 + A0 e^{sigma t} cos kx
//     gives sigma), the mirror asymmetry (0 for a mirror-symmetric field, the hand-computed ratio
//     for an asymmetric one, the worst snapshot of a run), the core profile rms (only the core
//     2 d from base and surface counts, only the last snapshot);
//   references: a row of the folder's CSV (with its source), the same measure on a reference
//     series, an analytic function of the case; and the refusals naming the file or the name.
// Written with the run-directory writer (granrt/run_output.hpp) into a temporary directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "../common/test_support.hpp"
#include "driver/benchmark_spec.hpp"
#include "driver/interface_amplitude.hpp"
#include "driver/mirror_asymmetry.hpp"
#include "driver/reference_value.hpp"
#include "driver/run_measures.hpp"
#include "granrt/case.hpp"
#include "granrt/errors.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "rt_linear_equal_viscosity/growth_rate_reference.hpp"

namespace {

namespace bm = granrt::benchmarks;
using granrt::TimeSeries;
using granrt::diag::Field;
using granrt::diag::Grid;
using testsupport::TempDir;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---- series measures ----------------------------------------------------------------------------

// v_rms(t) sampled every 0.1 s: the parabola 2 - 3 (t - 1.37)^2 up to t = 2 (its maximum between
// samples), then a rise to a higher second maximum at t = 4 and a fall. The parabola refinement
// is exact for a parabola.
TimeSeries vrms_series() {
  TimeSeries s({"t", "vrms"});
  const double v2 = 2 - 3 * 0.63 * 0.63;  // v at t = 2
  for (int j = 0; j <= 60; ++j) {
    const double t = 0.1 * j;
    const double v = t <= 2.0 ? 2 - 3 * (t - 1.37) * (t - 1.37) : t <= 4.0 ? v2 + (t - 2.0) : v2 + 2.0 - (t - 4.0);
    s.add_row({t, v});
  }
  return s;
}

TEST(BenchmarkSeriesMeasure, FirstVrmsPeakIsTheFirstMaximumBetweenSamples) {
  const TimeSeries s = vrms_series();
  EXPECT_NEAR(*bm::series_measure("vrms_first_peak_time", s), 1.37, 1e-12);
  EXPECT_NEAR(*bm::series_measure("vrms_first_peak_value", s), 2.0, 1e-12);
}

TEST(BenchmarkSeriesMeasure, NoVrmsPeakBeforeTheEndIsNotANumber) {
  TimeSeries s({"t", "vrms"});
  for (int j = 0; j <= 10; ++j) s.add_row({0.1 * j, 1e-3 * std::exp(0.1 * j)});  // still growing
  EXPECT_TRUE(std::isnan(*bm::series_measure("vrms_first_peak_time", s)));
  EXPECT_TRUE(std::isnan(*bm::series_measure("vrms_first_peak_value", s)));
}

// SI(t) every 0.2 s over [0, 10]: 0.1 + 0.2 t up to t = 3, then a plateau 0.7 +- 0.05 alternating
// over the last 20 % of the 51 samples (the last 10), 0.7 between.
TimeSeries si_series() {
  TimeSeries s({"t", "si"});
  for (int j = 0; j <= 50; ++j) {
    const double t = 0.2 * j;
    double si = t <= 3.0 ? 0.1 + 0.2 * t : 0.7;
    if (j > 40) si += (j % 2 ? 0.05 : -0.05);
    s.add_row({t, si});
  }
  return s;
}

TEST(BenchmarkSeriesMeasure, SiPlateauIsTheMeanOfTheLastFifthOfTheSamples) {
  EXPECT_NEAR(*bm::series_measure("si_plateau", si_series()), 0.7, 1e-12);
}

TEST(BenchmarkSeriesMeasure, SiHalfTimeIsWhenSiIsHalfWayFromItsStartToThePlateau) {
  // Half-way from 0.1 to 0.7 is 0.4, reached on the linear rise at t = 1.5 (between samples).
  EXPECT_NEAR(*bm::series_measure("si_half_time", si_series()), 1.5, 1e-12);
}

TEST(BenchmarkSeriesMeasure, ARunMeasureIsNotASeriesMeasure) {
  EXPECT_FALSE(bm::series_measure("mirror_asymmetry", si_series()).has_value());
  EXPECT_FALSE(bm::series_measure("no_such_measure", si_series()).has_value());
}

// ---- run-directory measures ---------------------------------------------------------------------

// A run directory of the default case with `overrides`: case.resolved.toml, timeseries.csv (one
// row per snapshot), data.h5 and the c snapshots given (time, field).
granrt::Case write_run(const std::string& dir, const std::vector<std::string>& overrides,
                       const std::vector<std::pair<double, Field>>& snapshots) {
  granrt::Case c;
  for (const auto& o : overrides) c.set_from_string(o);
  c.resolve();
  granrt::RunDirectory rd(dir, false);
  rd.write_case(c);
  granrt::RunOutput out(rd, c, snapshots.front().second.grid, "continuum");
  TimeSeries ts({"t", "si"});
  granrt::diag::SpaceTime st(snapshots.front().second.grid.W);
  for (const auto& [t, f] : snapshots) {
    out.write_fields(t, {{"c", &f}});
    ts.add_row({t, 0.0});
    st.add(t, std::vector<double>(static_cast<size_t>(f.grid.nx), 0.5));
  }
  out.update(ts, st);
  return c;
}

// The case's field grid: W x H in metres (default case: 80 d x 20 d, d = 6 mm).
Grid grid_of_case(int nx, int nz) {
  const granrt::Case c;
  return testsupport::make_grid(nx, nz, c.length_m("geometry.W"), c.length_m("geometry.H"));
}

// Heavy (c = 1) above z_i(x) = H/2 + a cos(k x), light below; the cell holding the interface is
// filled with the fraction of it above, so the column content int c dz is H - z_i exactly.
Field sharp_interface(const Grid& g, double a, double k) {
  Field c(g);
  for (int i = 0; i < g.nx; ++i) {
    const double zi = 0.5 * g.H + a * std::cos(k * g.x(i));
    for (int kz = 0; kz < g.nz; ++kz) c(i, kz) = std::clamp(((kz + 1) * g.dz() - zi) / g.dz(), 0.0, 1.0);
  }
  return c;
}

TEST(BenchmarkRunMeasure, InterfaceAmplitudeIsTheDisplacementOfTheInterfaceMode) {
  const Grid g = grid_of_case(32, 16);
  const double k = 2 * std::numbers::pi * 2 / g.W;
  for (const double a : {-2e-3, 1e-4, 5e-3}) EXPECT_NEAR(bm::interface_amplitude(sharp_interface(g, a, k), k), a, 1e-15) << a;
  // A mode of another wavelength does not project onto it.
  EXPECT_NEAR(bm::interface_amplitude(sharp_interface(g, 3e-3, 2 * k), k), 0.0, 1e-15);
}

TEST(BenchmarkRunMeasure, InterfaceGrowthRateOfAnExponentiallyGrowingMode) {
  TempDir tmp;
  const Grid g = grid_of_case(32, 16);
  const double k = 2 * std::numbers::pi / (40 * granrt::Case().length_unit_m());  // wavelength 40 d = W/2
  const double sigma = 0.7;
  std::vector<std::pair<double, Field>> snaps;
  for (int j = 0; j <= 6; ++j) snaps.emplace_back(0.5 * j, sharp_interface(g, 1e-3 * std::exp(sigma * 0.5 * j), k));
  write_run(tmp / "run", {"initial.perturbation_wavelength=40"}, snaps);
  EXPECT_NEAR(bm::run_measure("interface_growth_rate", tmp / "run", tmp.path(), ""), sigma, 1e-9);
}

TEST(BenchmarkRunMeasure, MirrorSymmetricFieldHasNoAsymmetry) {
  // c(x) = c(W - x) built cell by cell (cell i <-> nx - 1 - i), with lateral structure in every row.
  const Grid g = grid_of_case(10, 4);
  Field c(g);
  for (int kz = 0; kz < g.nz; ++kz)
    for (int i = 0; i < g.nx / 2; ++i) c(i, kz) = c(g.nx - 1 - i, kz) = 0.1 * (i + 1) + 0.05 * kz;
  const bm::MirrorAsymmetry m = bm::mirror_asymmetry(c);
  EXPECT_EQ(m.asymmetry, 0.0);
  EXPECT_GT(m.lateral_deviation, 0.1);
  EXPECT_EQ(m.ratio(), 0.0);
}

TEST(BenchmarkRunMeasure, MirrorAsymmetryIsMeasuredAgainstTheLateralStructure) {
  // One row [1, 0, 0, 0]: |c - mirror| at most 1, row mean 1/4, so the deviation is 3/4: ratio 4/3.
  Field c(grid_of_case(4, 1));
  c(0, 0) = 1.0;
  EXPECT_DOUBLE_EQ(bm::mirror_asymmetry(c).asymmetry, 1.0);
  EXPECT_DOUBLE_EQ(bm::mirror_asymmetry(c).lateral_deviation, 0.75);
  EXPECT_DOUBLE_EQ(bm::mirror_asymmetry(c).ratio(), 4.0 / 3.0);
  // A laterally uniform field has nothing to break: ratio 0.
  EXPECT_EQ(bm::mirror_asymmetry(Field(grid_of_case(4, 3), 0.3)).ratio(), 0.0);
}

TEST(BenchmarkRunMeasure, MirrorAsymmetryOfARunIsItsWorstSnapshot) {
  TempDir tmp;
  const Grid g = grid_of_case(4, 1);
  Field symmetric(g), asymmetric(g);
  symmetric(0, 0) = symmetric(3, 0) = 1.0;
  asymmetric(0, 0) = 1.0;
  write_run(tmp / "run", {}, {{0.0, symmetric}, {1.0, asymmetric}, {2.0, symmetric}});
  EXPECT_DOUBLE_EQ(bm::run_measure("mirror_asymmetry", tmp / "run", tmp.path(), ""), 4.0 / 3.0);
}

TEST(BenchmarkRunMeasure, CoreProfileRmsComparesTheLastSnapshotInTheCore) {
  // H = 20 d on 10 rows of 2 d: c_bar(row k) = 0.1 k at the last snapshot. The reference profile
  // at the row centres z = 1, 3, ..., 19 d differs by +-0.05 in the core (3..17 d) and by 5 at
  // 1 d and 19 d, within 2 d of base and surface, which the measure leaves out.
  TempDir tmp;
  const Grid g = grid_of_case(6, 10);
  Field early(g, 0.9), last(g);
  for (int kz = 0; kz < g.nz; ++kz)
    for (int i = 0; i < g.nx; ++i) last(i, kz) = 0.1 * kz;
  write_run(tmp / "run", {}, {{0.0, early}, {1.0, last}});
  std::string csv = "z_over_d,c\n";
  for (int kz = 0; kz < g.nz; ++kz) {
    const double z = 2 * kz + 1, off = (kz == 0 || kz == g.nz - 1) ? 5.0 : (kz % 2 ? 0.05 : -0.05);
    csv += std::to_string(z) + "," + std::to_string(0.1 * kz + off) + "\n";
  }
  testsupport::spit(tmp / "dem_profile.csv", csv);
  EXPECT_NEAR(bm::run_measure("core_profile_rms", tmp / "run", tmp.path(), "dem_profile.csv"), 0.05, 1e-12);
}

TEST(BenchmarkRunMeasure, SeriesMeasuresOfARunReadItsTimeseries) {
  TempDir tmp;
  const Grid g = grid_of_case(4, 2);
  std::vector<std::pair<double, Field>> snaps;
  for (int j = 0; j < 3; ++j) snaps.emplace_back(1.0 * j, Field(g, 0.5));
  write_run(tmp / "run", {}, snaps);
  testsupport::spit(tmp / "run/timeseries.csv", si_series().csv());
  EXPECT_NEAR(bm::run_measure("si_plateau", tmp / "run", tmp.path(), ""), 0.7, 1e-12);
}

TEST(BenchmarkRunMeasure, RefusesAnUnknownMeasureNamingIt) {
  TempDir tmp;
  write_run(tmp / "run", {}, {{0.0, Field(grid_of_case(4, 2), 0.5)}});
  try {
    bm::run_measure("si_plateu", tmp / "run", tmp.path(), "");
    FAIL() << "an unknown measure was measured";
  } catch (const granrt::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "unknown measure 'si_plateu'")) << e.what();
  }
}

// ---- references ---------------------------------------------------------------------------------

bm::BenchmarkSpec benchmark_in(const std::string& dir) {
  bm::BenchmarkSpec b;
  b.dir = dir;
  return b;
}

bm::QuantitySpec quantity(const std::string& name, const std::string& measure, bm::ReferenceSpec::Kind kind,
                          const std::string& ref_name) {
  bm::QuantitySpec q;
  q.name = name;
  q.measure = measure;
  q.reference.kind = kind;
  q.reference.name = ref_name;
  return q;
}

TEST(BenchmarkReference, CsvRowOfTheQuantityWithItsSource) {
  TempDir tmp;
  testsupport::spit(tmp / "reference.csv",
                    "quantity,value,source\n"
                    "t_peak,208.99,\"van Keken et al. 1997, Table 2\"\n"
                    "v_peak,3.0916e-3,van Keken et al. 1997, JGR 102, Table 2\n");
  const bm::BenchmarkSpec b = benchmark_in(tmp.path());
  const granrt::Case c;
  const bm::ReferenceValue r = bm::reference_value(b, quantity("v_peak", "vrms_first_peak_value", bm::ReferenceSpec::Kind::csv, "reference.csv"), c);
  EXPECT_EQ(r.value, 3.0916e-3);
  EXPECT_EQ(r.source, "van Keken et al. 1997, JGR 102, Table 2");  // the source may hold commas
  EXPECT_EQ(bm::reference_value(b, quantity("t_peak", "vrms_first_peak_time", bm::ReferenceSpec::Kind::csv, "reference.csv"), c).value,
            208.99);
  try {
    bm::reference_value(b, quantity("u_peak", "vrms_first_peak_value", bm::ReferenceSpec::Kind::csv, "reference.csv"), c);
    FAIL() << "a missing row was read";
  } catch (const granrt::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "reference.csv: no row 'u_peak'")) << e.what();
  }
  testsupport::spit(tmp / "bad.csv", "name,value\nv_peak,1\n");
  try {
    bm::reference_value(b, quantity("v_peak", "vrms_first_peak_value", bm::ReferenceSpec::Kind::csv, "bad.csv"), c);
    FAIL() << "a CSV without the header was read";
  } catch (const granrt::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "bad.csv: header must be quantity,value,source")) << e.what();
  }
}

TEST(BenchmarkReference, SeriesReferenceIsTheSameMeasureOnTheReferenceSeries) {
  TempDir tmp;
  testsupport::spit(tmp / "dem_si.csv", si_series().csv());
  const bm::BenchmarkSpec b = benchmark_in(tmp.path());
  const granrt::Case c;
  const bm::ReferenceValue r = bm::reference_value(b, quantity("t_1/2", "si_half_time", bm::ReferenceSpec::Kind::series, "dem_si.csv"), c);
  EXPECT_NEAR(r.value, 1.5, 1e-12);
  EXPECT_TRUE(contains(r.source, "dem_si.csv")) << r.source;
  // A measure that needs a run directory cannot be applied to a series.
  try {
    bm::reference_value(b, quantity("asym", "mirror_asymmetry", bm::ReferenceSpec::Kind::series, "dem_si.csv"), c);
    FAIL() << "a run measure was applied to a series";
  } catch (const granrt::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "'mirror_asymmetry' is not a series measure")) << e.what();
  }
}

TEST(BenchmarkReference, AnalyticReferenceIsItsFunctionOfTheResolvedCase) {
  const granrt::Case c = granrt::load_case(std::string(GRANRT_SOURCE_DIR) + "/benchmarks/rt_linear_equal_viscosity/case.toml");
  const bm::BenchmarkSpec b = benchmark_in(std::string(GRANRT_SOURCE_DIR) + "/benchmarks/rt_linear_equal_viscosity");
  EXPECT_EQ(bm::reference_value(b, quantity("sigma", "interface_growth_rate", bm::ReferenceSpec::Kind::analytic, "rt_linear_growth_rate"), c).value,
            bm::rt_linear_growth_rate(c));
  try {
    bm::reference_value(b, quantity("sigma", "interface_growth_rate", bm::ReferenceSpec::Kind::analytic, "rt_growth"), c);
    FAIL() << "an unregistered analytic reference was evaluated";
  } catch (const granrt::InputError& e) {
    EXPECT_TRUE(contains(e.what(), "unknown analytic reference 'rt_growth'")) << e.what();
  }
}

}  // namespace
